//! The controllers, one Levenberg-Marquardt step and the simulator step in
//! `f32` against the same code in `f64`, on the generated UR5e.
//!
//! The `f32` robot is [`Rounded`]: the generated `f64` UR5e with every
//! result rounded to `f32` (each entry within `u|x|`, `u = 2⁻²⁴` the unit
//! roundoff of `f32`). That isolates the runtime's own `f32` arithmetic: a
//! robot emitted in `f32` has its own, larger, error, which is the
//! generator's to bound. Inputs are drawn as `f32` values and widened
//! (exactly) for the `f64` run, so both runs see the same numbers and every
//! difference is rounding inside the `f32` run.
//!
//! Each tolerance is a first-order rounding-error bound, derived in the
//! comment at its test from the operations the code performs: `γ_k =
//! k u / (1 − k u)` for `k` roundings (Higham, *Accuracy and Stability of
//! Numerical Algorithms*, §3.1), times the magnitudes involved and, where a
//! computed quantity feeds a nonlinear map, that map's derivative. Each
//! test also reports how much of its bound the worst case used, and
//! asserts the bound is not vacuous (the worst case uses at least 1e-4 of
//! it).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use nalgebra::{Matrix3, SMatrix, SVector, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use symdyn_generated::Ur5e;
use symdyn_runtime::control::{
    ComputedTorque, Controller, Gains, JointTarget, PdGravity, Pid, PidGains,
};
use symdyn_runtime::ik::{LevenbergMarquardt, LmStep, so3_error};
use symdyn_runtime::linearize::DynamicsDerivatives;
use symdyn_runtime::simulate::{SimConfig, Simulator, State};
use symdyn_runtime::{Dynamics, Jacobian, JointMatrix, JointVector, Kinematics, RigidTransform};

// ---------------------------------------------------------------------------
// A counting global allocator, per thread.

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations<T>(f: impl FnOnce() -> T) -> (usize, T) {
    let before = ALLOCATIONS.with(Cell::get);
    let out = f();
    (ALLOCATIONS.with(Cell::get) - before, out)
}

// ---------------------------------------------------------------------------
// The f32 robot and the error model.

/// Unit roundoff of `f32`.
const U: f64 = 1.0 / (1u64 << 24) as f64;

/// `γ_k = k u / (1 − k u)`: the bound on `k` accumulated roundings.
fn gamma(k: f64) -> f64 {
    k * U / (1.0 - k * U)
}

/// The generated UR5e in `f32`: each result the `f64` one rounded.
struct Rounded;

fn wide<const R: usize, const C: usize>(m: &SMatrix<f32, R, C>) -> SMatrix<f64, R, C> {
    m.map(f64::from)
}

fn round<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> SMatrix<f32, R, C> {
    m.map(|x| x as f32)
}

impl Kinematics<6, f32> for Rounded {
    fn joint_names(&self) -> [&str; 6] {
        Ur5e.joint_names()
    }
    fn q_min(&self) -> JointVector<6, f32> {
        round(&Ur5e.q_min())
    }
    fn q_max(&self) -> JointVector<6, f32> {
        round(&Ur5e.q_max())
    }
    fn fk(&self, q: &JointVector<6, f32>) -> RigidTransform<f32> {
        Ur5e.fk(&wide(q)).cast()
    }
    fn jacobian(&self, q: &JointVector<6, f32>) -> Jacobian<6, f32> {
        round(&Ur5e.jacobian(&wide(q)))
    }
}

impl Dynamics<6, f32> for Rounded {
    fn mass_matrix(&self, q: &JointVector<6, f32>) -> JointMatrix<6, f32> {
        round(&Ur5e.mass_matrix(&wide(q)))
    }
    fn gravity(&self, q: &JointVector<6, f32>) -> JointVector<6, f32> {
        round(&Ur5e.gravity(&wide(q)))
    }
    fn coriolis_matrix(
        &self,
        q: &JointVector<6, f32>,
        qd: &JointVector<6, f32>,
    ) -> JointMatrix<6, f32> {
        round(&Ur5e.coriolis_matrix(&wide(q), &wide(qd)))
    }
    fn inverse_dynamics(
        &self,
        q: &JointVector<6, f32>,
        qd: &JointVector<6, f32>,
        qdd: &JointVector<6, f32>,
    ) -> JointVector<6, f32> {
        round(&Ur5e.inverse_dynamics(&wide(q), &wide(qd), &wide(qdd)))
    }
    fn forward_dynamics(
        &self,
        q: &JointVector<6, f32>,
        qd: &JointVector<6, f32>,
        tau: &JointVector<6, f32>,
    ) -> JointVector<6, f32> {
        round(&Ur5e.forward_dynamics(&wide(q), &wide(qd), &wide(tau)))
    }
    fn kinetic_energy(&self, q: &JointVector<6, f32>, qd: &JointVector<6, f32>) -> f32 {
        Ur5e.kinetic_energy(&wide(q), &wide(qd)) as f32
    }
    fn potential_energy(&self, q: &JointVector<6, f32>) -> f32 {
        Ur5e.potential_energy(&wide(q)) as f32
    }
}

fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// Uniform in `[−s, s]`, as `f32`.
fn random32<const N: usize>(s: f64, rng: &mut ChaCha8Rng) -> SVector<f32, N> {
    SVector::from_fn(|_, _| rng.random_range(-s..=s) as f32)
}

/// The worst `|a − b| / bound` over the entries, asserting each within its bound.
fn check<const N: usize>(
    what: &str,
    a: &SVector<f64, N>,
    b: &SVector<f64, N>,
    bound: &SVector<f64, N>,
) -> f64 {
    let mut worst = 0.0f64;
    for i in 0..N {
        let d = (a[i] - b[i]).abs();
        assert!(
            d <= bound[i],
            "{what}[{i}]: |{} − {}| = {d:e} exceeds the bound {:e}",
            a[i],
            b[i],
            bound[i]
        );
        worst = worst.max(d / bound[i]);
    }
    worst
}

// ---------------------------------------------------------------------------
// Controllers.

/// A random target near a random state: `q_d = q + [−0.1, 0.1]`, `q̇_d ∈
/// [−1, 1]`, `q̈_d ∈ [−5, 5]`, at `q ∈ [−π, π]`, `q̇ ∈ [−2, 2]`.
fn random_case(
    r: &mut ChaCha8Rng,
) -> (
    JointVector<6, f32>,
    JointVector<6, f32>,
    JointTarget<6, f32>,
) {
    let q = random32::<6>(std::f64::consts::PI, r);
    let qd = random32::<6>(2.0, r);
    let target = JointTarget {
        q: q + random32::<6>(0.1, r),
        qd: random32::<6>(1.0, r),
        qdd: random32::<6>(5.0, r),
    };
    (q, qd, target)
}

/// Computed torque, `τ = ID(q, q̇, v)` with `v = q̈_d + Kp∘(q_d − q) + Kd∘(q̇_d − q̇)`.
///
/// In `f32`, `v` takes at most 4 roundings per term (a difference, a
/// product, two sums): `|δv| ≤ γ₄ V` with `V = |q̈_d| + |Kp∘e| + |Kd∘ė|`.
/// Inverse dynamics is linear in `v` with slope `M`, so the exact `ID` at
/// the rounded `v` is off by `M δv`, `|M δv| ≤ |M| γ₄ V`; the model then
/// rounds its result once: `|δτ| ≤ u (|τ| + |M| γ₄ V) + |M| γ₄ V`. The
/// gains `ω² = 400`, `2ζω = 40` are exact in `f32`.
#[test]
fn computed_torque_in_f32_is_the_f64_one_to_rounding() {
    let mut r = rng(32);
    let mut worst = 0.0f64;
    for _ in 0..500 {
        let (q, qd, target) = random_case(&mut r);
        let gains32 = Gains::<6, f32>::from_natural_frequency(20.0, 1.0);
        let mut ct32 = ComputedTorque::new(&Rounded, target, gains32);
        let mut ct64 = ComputedTorque::new(&Ur5e, target.cast::<f64>(), gains32.cast::<f64>());
        let (q64, qd64) = (wide(&q), wide(&qd));
        let tau32 = wide(&ct32.torque(0.0, &q, &qd));
        let tau64 = ct64.torque(0.0, &q64, &qd64);

        let t = target.cast::<f64>();
        let g = gains32.cast::<f64>();
        let v_mag = t.qdd.abs()
            + g.kp.component_mul(&(t.q - q64)).abs()
            + g.kd.component_mul(&(t.qd - qd64)).abs();
        let m = Ur5e.mass_matrix(&q64).abs();
        let mdv = m * (v_mag * gamma(4.0));
        let bound = (tau64.abs() + mdv) * U + mdv;
        worst = worst.max(check("computed torque", &tau32, &tau64, &bound));
    }
    println!("computed torque: worst case uses {worst:.3} of its bound");
    assert!(worst > 1e-4, "the bound is vacuous: {worst}");
}

/// Gravity-compensated PD, `τ = ĝ(q) + Kp∘e + Kd∘ė`: `ĝ` rounded by the
/// model and summed twice (3 roundings), `Kp∘e` a difference, a product and
/// two sums (4), `Kd∘ė` three: `|δτ| ≤ γ₄ (|g| + |Kp∘e| + |Kd∘ė|)`. The
/// gains are tuned in `f64` at one pose and rounded to `f32`, and the `f64`
/// controller uses those rounded gains, so both have the same.
#[test]
fn pd_gravity_in_f32_is_the_f64_one_to_rounding() {
    let mut r = rng(33);
    let hold = JointVector::<6>::new(0.0, -1.2, 1.4, -0.5, 1.2, 0.0);
    let gains32 = Gains::for_pose(&Ur5e, &hold, 20.0, 1.0).cast::<f32>();
    let g = gains32.cast::<f64>();
    let mut worst = 0.0f64;
    for _ in 0..500 {
        let (q, qd, target) = random_case(&mut r);
        let mut pd32 = PdGravity::new(&Rounded, target, gains32);
        let mut pd64 = PdGravity::new(&Ur5e, target.cast::<f64>(), g);
        let (q64, qd64) = (wide(&q), wide(&qd));
        let tau32 = wide(&pd32.torque(0.0, &q, &qd));
        let tau64 = pd64.torque(0.0, &q64, &qd64);
        let t = target.cast::<f64>();
        let mag = Ur5e.gravity(&q64).abs()
            + g.kp.component_mul(&(t.q - q64)).abs()
            + g.kd.component_mul(&(t.qd - qd64)).abs();
        worst = worst.max(check("PD", &tau32, &tau64, &(mag * gamma(4.0))));
    }
    println!("PD: worst case uses {worst:.3} of its bound");
    assert!(worst > 1e-4, "the bound is vacuous: {worst}");
}

/// PID over 50 calls at 1 kHz on random states near a fixed target.
///
/// The integral `I_k = clamp(I_{k−1} + e_k Δt)`: in `f32`, `Δt` is the
/// `f64` difference of the call times rounded (1 rounding), `e_k` one
/// difference, the product one more, the sum one; clamping does not
/// increase a difference. So `|δI_k| ≤ |δI_{k−1}| (1 + u) + γ₃ |e_k| Δt +
/// u (|I_{k−1}| + |e_k| Δt)`. The torque `ĝ + Kp∘e + Kd∘ė + Ki∘I` has at
/// most 5 roundings per term: `|δτ| ≤ γ₅ (|g| + |Kp∘e| + |Kd∘ė| + |Ki∘I|) +
/// |Ki| |δI| (1 + γ₅)`.
#[test]
fn pid_in_f32_is_the_f64_one_to_rounding() {
    let mut r = rng(34);
    let hold = JointVector::<6>::new(0.0, -1.2, 1.4, -0.5, 1.2, 0.0);
    let m = Ur5e.mass_matrix(&hold);
    let cap = JointVector::<6>::repeat(50.0);
    let gains32 = PidGains::from_mass_matrix(&m, 20.0, 1.0, 0.25, cap).cast::<f32>();
    let g = gains32.cast::<f64>();
    let mut worst = 0.0f64;
    for case in 0..20 {
        let (q0, _, target) = random_case(&mut r);
        let target = JointTarget {
            qdd: JointVector::zeros(),
            ..target
        };
        let mut pid32 = Pid::new(&Rounded, target, gains32);
        let mut pid64 = Pid::new(&Ur5e, target.cast::<f64>(), g);
        let t64 = target.cast::<f64>();
        let (mut di, mut i64_prev) = (JointVector::<6>::zeros(), JointVector::<6>::zeros());
        for k in 0..50 {
            let t = k as f64 * 1e-3;
            // The state wanders about the first one; the error keeps a sign
            // long enough for the integral to grow.
            let q = q0 + random32::<6>(0.01, &mut r);
            let qd = random32::<6>(0.5, &mut r);
            let (q64, qd64) = (wide(&q), wide(&qd));
            let tau32 = wide(&pid32.torque(t, &q, &qd));
            let tau64 = pid64.torque(t, &q64, &qd64);
            let e = t64.q - q64;
            if k > 0 {
                let dt = 1e-3;
                di = di * (1.0 + U)
                    + e.abs() * (gamma(3.0) * dt)
                    + (i64_prev.abs() + e.abs() * dt) * U;
            }
            let i64_now = *pid64.integral();
            let mag = Ur5e.gravity(&q64).abs()
                + g.pd.kp.component_mul(&e).abs()
                + g.pd.kd.component_mul(&(t64.qd - qd64)).abs()
                + g.ki.component_mul(&i64_now).abs();
            let bound = mag * gamma(5.0) + g.ki.abs().component_mul(&di) * (1.0 + gamma(5.0));
            let what = format!("PID case {case} call {k}");
            worst = worst.max(check(&what, &tau32, &tau64, &bound));
            let i32_now = wide(pid32.integral());
            check(
                &format!("{what} integral"),
                &i32_now,
                &i64_now,
                &(di + i64_now.abs() * 1e-15),
            );
            i64_prev = i64_now;
        }
    }
    println!("PID: worst case uses {worst:.3} of its bound");
    assert!(worst > 1e-4, "the bound is vacuous: {worst}");
}

// ---------------------------------------------------------------------------
// One Levenberg-Marquardt step.

/// One LM step (full pose, clamped limits; UR5e limits ±2π, far from the
/// states drawn) from random `q ∈ [−2, 2]⁶` towards the pose at `q` plus
/// `[−0.05, 0.05]⁶`. In `f64` the step is `q' = q + Δq`, `Δq = Jᵀ y`,
/// `A y = e`, `A = J Jᵀ + λ I`, `λ = w E + λ̄` (μ = 1 at the start); the test
/// recomputes it and checks that the solver's `f64` step is that.
///
/// The `f32` step's error is bounded componentwise to first order, with
/// `P = Jᵀ A⁻¹` (the step's derivative by `e`) carrying every error of `e`,
/// `A` and `λ` into `Δq`:
/// - the error `e = [p_d − p; R log(Rᵀ R_d)]`: `p` rounded and the
///   difference, `|δe_p| ≤ u (|p| + |p_d − p|)` (plus the target's change
///   `|δp_d|`); `M = Rᵀ R_d` from rounded factors in 3-term sums, `|δM| ≤
///   γ₄ |R|ᵀ|R_d| + |R|ᵀ|δR_d|` (`δR_d`: how the target's orthonormalisation
///   in `f32` and in `f64` differ, measured: it is input); `log` on the
///   branch `cos θ ≥ 0` is `ξ = s f(θ)`, `s = vee(M)`, `f = θ / sin θ ≤
///   1.05` and `|s f'(θ)| ≤ 0.1` for `θ ≤ 0.5`, `|δθ| ≤ ‖δs‖ + ½ |δ tr M|`:
///   `|δξ| ≤ 1.05 |δs| + 0.1 (‖δs‖ + ½ |δ tr M|) + γ₈ |ξ|` (its own
///   roundings: `vee`, the trace, the norm, `atan2`, `f` and the product);
///   then `e_r = R ξ`: `|δe_r| ≤ |R| |δξ| + γ₄ |R||ξ|`;
/// - `J` rounded (`|δJ| ≤ u |J|`): `δΔq = δJᵀ y − P (δJ Jᵀ + J δJᵀ) y`;
/// - `A` formed in 6-term dot products (`γ₈ |J||J|ᵀ`) plus `λ` (one more
///   rounding), Cholesky and the two triangular solves (backward error
///   `γ_{3n+1} |L||Lᵀ|`, Higham Thm 10.4, n = 6): `|ΔA| ≤ γ₈ |J||J|ᵀ +
///   γ₁₉ |L||Lᵀ| + u λ I`, giving `|P| |ΔA| |y|`;
/// - `λ` from the rounded `E = ½ ‖e‖²` (`|δE| ≤ |e|·|δe| + γ₈ E`) and 4
///   roundings of its own: `|δλ| ≤ w |δE| + γ₄ λ`, giving `|P| |y| |δλ|`;
/// - `Jᵀ y` (6-term sums, `γ₆ |J|ᵀ|y|`) and `q + Δq` (`u |q'|`).
///
/// Second-order terms (products of two errors of order 1e-7 against terms
/// of order 1e-7 · ‖P‖) are covered by a factor 1.01. Both steps must be
/// accepted (the trial lowers `E` by orders of magnitude, so rounding
/// cannot flip the decision).
#[test]
fn one_lm_step_in_f32_is_the_f64_one_to_rounding() {
    let mut r = rng(35);
    let lm = LevenbergMarquardt::default();
    let mut worst = 0.0f64;
    for case in 0..300 {
        let q = random32::<6>(2.0, &mut r);
        let q64 = wide(&q);
        let target64 = Ur5e.fk(&(q64 + wide(&random32::<6>(0.05, &mut r))));
        let target32: RigidTransform<f32> = target64.cast();
        let target_in = target32.cast::<f64>();

        let (p64, mut it64) = lm.problem(&Ur5e, &target_in, &q64).unwrap();
        let (p32, mut it32) = lm.problem(&Rounded, &target32, &q).unwrap();
        assert!(!p32.seed_clamped() && !p64.seed_clamped());

        // The f64 step by hand.
        let (pose, j) = Ur5e.fk_jacobian(&q64);
        let t = p64.target();
        let e = so3_error(&pose, t);
        let cost = 0.5 * e.norm_squared();
        let lambda = lm.error_damping * cost + lm.min_damping;
        let id6 = SMatrix::<f64, 6, 6>::identity();
        let a = j * j.transpose() + id6 * lambda;
        let chol = a.cholesky().unwrap();
        let y = chol.solve(&e);
        let q_new = q64 + j.transpose() * y;
        let p = j.transpose() * chol.inverse();

        // The error of e.
        let (rot, ja) = (pose.rotation.abs(), j.abs());
        let dr_d = (wide_m(&p32.target().rotation) - t.rotation).abs();
        let dp_d = (wide3(&p32.target().translation) - t.translation).abs();
        let dp = target_in.translation - pose.translation;
        let dep = (pose.translation.abs() + dp.abs()) * U + dp_d;
        let m_err = pose.rotation.transpose() * t.rotation;
        let theta = e.fixed_rows::<3>(3).norm();
        assert!(
            theta <= 0.5 && m_err.trace() >= 1.0,
            "case {case}: angle {theta}"
        );
        let dm = rot.transpose() * t.rotation.abs() * gamma(4.0) + rot.transpose() * dr_d;
        let ds = nalgebra::Vector3::new(
            0.5 * (dm[(2, 1)] + dm[(1, 2)]),
            0.5 * (dm[(0, 2)] + dm[(2, 0)]),
            0.5 * (dm[(1, 0)] + dm[(0, 1)]),
        );
        let dtr = dm[(0, 0)] + dm[(1, 1)] + dm[(2, 2)];
        let xi = pose.rotation.transpose() * e.fixed_rows::<3>(3);
        let dxi = ds * 1.05
            + nalgebra::Vector3::repeat(0.1 * (ds.norm() + 0.5 * dtr))
            + xi.abs() * gamma(8.0);
        let der = rot * dxi + rot * xi.abs() * gamma(4.0);
        let de = Vector6::new(dep.x, dep.y, dep.z, der.x, der.y, der.z);

        // Into Δq.
        let pa = p.abs();
        let ya = y.abs();
        let from_e = pa * de;
        let dj = ja * U;
        let from_j = dj.transpose() * ya
            + pa * (dj * (j.transpose() * y).abs() + ja * (dj.transpose() * ya));
        let l = chol.l();
        let da = ja * ja.transpose() * gamma(8.0)
            + l.abs() * l.abs().transpose() * gamma(19.0)
            + id6 * (U * lambda);
        let from_a = pa * (da * ya);
        let d_cost = e.abs().dot(&de) + gamma(8.0) * cost;
        let dlambda = lm.error_damping * d_cost + gamma(4.0) * lambda;
        let from_lambda = pa * ya * dlambda;
        let product = ja.transpose() * ya * gamma(6.0);
        let bound = (from_e + from_j + from_a + from_lambda + product) * 1.01 + q_new.abs() * U;

        let (n, out64) = allocations(|| lm.step(&Ur5e, &p64, &mut it64).unwrap());
        assert_eq!(n, 0, "the f64 step allocated");
        let (n, out32) = allocations(|| lm.step(&Rounded, &p32, &mut it32).unwrap());
        assert_eq!(n, 0, "the f32 step allocated");
        assert_eq!(
            (out64, out32),
            (LmStep::Accepted, LmStep::Accepted),
            "case {case}"
        );
        // The solver's f64 step is the formula (to f64 rounding, which the
        // Cholesky variants order differently).
        let d64 = (it64.q() - q_new).norm();
        assert!(
            d64 <= 1e-9 * (1.0 + q_new.norm()),
            "case {case}: f64 step off by {d64:e}"
        );
        let what = format!("LM step, case {case}");
        worst = worst.max(check(&what, &wide(it32.q()), it64.q(), &bound));
    }
    println!("LM step: worst case uses {worst:.4} of its bound");
    assert!(worst > 1e-4, "the bound is vacuous: {worst}");
}

fn wide_m(m: &Matrix3<f32>) -> Matrix3<f64> {
    m.map(f64::from)
}

fn wide3(v: &nalgebra::Vector3<f32>) -> nalgebra::Vector3<f64> {
    v.map(f64::from)
}

// ---------------------------------------------------------------------------
// One simulator step.

/// `|D| |δx|`: the first-order change of forward dynamics under a state error.
fn propagate(
    d: &symdyn_runtime::linearize::ForwardDynamicsDerivatives<6>,
    dq: &JointVector<6>,
    dv: &JointVector<6>,
) -> JointVector<6> {
    d.dqdd_dq.abs() * dq + d.dqdd_dqd.abs() * dv
}

/// One RK4 step at 1 kHz in `f32` against `f64`, from random states under
/// random torques (gravity plus `[−5, 5]` N·m).
///
/// The test recomputes the `f64` stages (and checks the simulator's `f64`
/// step is bit for bit that arithmetic), and bounds the `f32` step's error
/// stage by stage, componentwise, to first order: each forward-dynamics
/// result is rounded once by the model (`u |k|`) and moves with its inputs'
/// errors through `∂q̈/∂q` and `∂q̈/∂q̇` (the generated derivatives at that
/// stage's state); each stage update `x + k h` rounds `h` (from the `f64`
/// step), the product and the sum (`γ₂ |k| h + u |x + k h|`); the final
/// combination `k₁ + 2k₂ + 2k₃ + k₄` three sums (`γ₃` on the sum of
/// magnitudes), the product by `h/6` two more. Second-order terms (products
/// of two errors of order `10⁻⁷`) are covered by a factor 1.01.
#[test]
fn one_simulator_step_in_f32_is_the_f64_one_to_rounding() {
    let mut r = rng(36);
    let dt = 1e-3;
    let sim32 = Simulator::new(&Rounded, SimConfig::default()).unwrap();
    let sim64 = Simulator::new(&Ur5e, SimConfig::default()).unwrap();
    let (h2, h) = (0.5 * dt, dt);
    let mut worst = 0.0f64;
    for case in 0..300 {
        let q = random32::<6>(std::f64::consts::PI, &mut r);
        let qd = random32::<6>(1.0, &mut r);
        let tau = round(&Ur5e.gravity(&wide(&q))) + random32::<6>(5.0, &mut r);
        let (q0, v0, tau64) = (wide(&q), wide(&qd), wide(&tau));

        let fd = |q: &JointVector<6>, v: &JointVector<6>| {
            Ur5e.forward_dynamics_derivatives(q, v, &tau64)
        };
        let d1 = fd(&q0, &v0);
        let k1v = d1.qdd;
        let (q2, v2) = (q0 + v0 * h2, v0 + k1v * h2);
        let d2 = fd(&q2, &v2);
        let k2v = d2.qdd;
        let (q3, v3) = (q0 + v2 * h2, v0 + k2v * h2);
        let d3 = fd(&q3, &v3);
        let k3v = d3.qdd;
        let (q4, v4) = (q0 + v3 * h, v0 + k3v * h);
        let d4 = fd(&q4, &v4);
        let k4v = d4.qdd;
        let q_end = q0 + (v0 + v2 * 2.0 + v3 * 2.0 + v4) * (dt / 6.0);
        let v_end = v0 + (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (dt / 6.0);

        let mut s64 = State {
            t: 0.0,
            q: q0,
            qd: v0,
        };
        let (n, res) = allocations(|| sim64.step(&mut s64, &tau64));
        res.unwrap();
        assert_eq!(n, 0);
        // The derivatives' `qdd` and the plant's forward dynamics agree to
        // rounding, not bit for bit: the bit-exact check of the simulator's
        // arithmetic runs the stages through the plant's forward dynamics.
        let f = |q: &JointVector<6>, v: &JointVector<6>| Ur5e.forward_dynamics(q, v, &tau64);
        let a1 = f(&q0, &v0);
        let (b2, c2) = (q0 + v0 * h2, v0 + a1 * h2);
        let a2 = f(&b2, &c2);
        let (b3, c3) = (q0 + c2 * h2, v0 + a2 * h2);
        let a3 = f(&b3, &c3);
        let (b4, c4) = (q0 + c3 * h, v0 + a3 * h);
        let a4 = f(&b4, &c4);
        let exact = (
            q0 + (v0 + c2 * 2.0 + c3 * 2.0 + c4) * (dt / 6.0),
            v0 + (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (dt / 6.0),
        );
        assert_eq!((s64.q, s64.qd), exact, "case {case}: the f64 step changed");

        let mut s32 = State { t: 0.0, q, qd };
        let (n, res) = allocations(|| sim32.step(&mut s32, &tau));
        res.unwrap();
        assert_eq!(n, 0);

        let g2 = gamma(2.0);
        // Stage 1: inputs exact, one rounding of q̈.
        let dk1 = k1v.abs() * U;
        let dq2 = v0.abs() * (g2 * h2) + q2.abs() * U;
        let dv2 = (dk1 * (1.0 + g2) + k1v.abs() * g2) * h2 + v2.abs() * U;
        let p2 = propagate(&d2, &dq2, &dv2);
        let dk2 = p2 + (k2v.abs() + p2) * U;
        let dq3 = (dv2 * (1.0 + g2) + v2.abs() * g2) * h2 + q3.abs() * U;
        let dv3 = (dk2 * (1.0 + g2) + k2v.abs() * g2) * h2 + v3.abs() * U;
        let p3 = propagate(&d3, &dq3, &dv3);
        let dk3 = p3 + (k3v.abs() + p3) * U;
        let dq4 = (dv3 * (1.0 + g2) + v3.abs() * g2) * h + q4.abs() * U;
        let dv4 = (dk3 * (1.0 + g2) + k3v.abs() * g2) * h + v4.abs() * U;
        let p4 = propagate(&d4, &dq4, &dv4);
        let dk4 = p4 + (k4v.abs() + p4) * U;
        let g3 = gamma(3.0);
        let h6 = dt / 6.0;
        let sq = v0.abs() + v2.abs() * 2.0 + v3.abs() * 2.0 + v4.abs();
        let dsq = dv2 * 2.0 + dv3 * 2.0 + dv4 + sq * g3;
        let sv = k1v.abs() + k2v.abs() * 2.0 + k3v.abs() * 2.0 + k4v.abs();
        let dsv = dk1 + dk2 * 2.0 + dk3 * 2.0 + dk4 + sv * g3;
        let bq = ((dsq * (1.0 + g2) + sq * g2) * h6 + q_end.abs() * U) * 1.01;
        let bv = ((dsv * (1.0 + g2) + sv * g2) * h6 + v_end.abs() * U) * 1.01;
        // The derivatives' q̈ and the plant's differ by f64 rounding.
        let slack = |x: &JointVector<6>| x.abs() * 1e-12 + JointVector::repeat(1e-300);
        let wq = check("q", &wide(&s32.q), &s64.q, &(bq + slack(&q_end)));
        let wv = check("q̇", &wide(&s32.qd), &s64.qd, &(bv + slack(&v_end)));
        worst = worst.max(wq).max(wv);
    }
    println!("simulator step: worst case uses {worst:.3} of its bound");
    assert!(worst > 1e-4, "the bound is vacuous: {worst}");
}

/// A controller tick in `f32` allocates nothing either.
#[test]
fn f32_controllers_do_not_allocate() {
    let mut r = rng(37);
    let (q, qd, target) = random_case(&mut r);
    let gains = Gains::<6, f32>::from_natural_frequency(20.0, 1.0);
    let mut ct = ComputedTorque::new(&Rounded, target, gains);
    let mut pd = PdGravity::new(&Rounded, target, gains);
    let pid_gains = PidGains::new(gains, JointVector::repeat(1.0), JointVector::repeat(10.0));
    let mut pid = Pid::new(&Rounded, target, pid_gains);
    let (n, _) = allocations(|| {
        (
            ct.torque(0.0, &q, &qd),
            pd.torque(0.0, &q, &qd),
            pid.torque(0.0, &q, &qd),
            pid.torque(1e-3, &q, &qd),
        )
    });
    assert_eq!(n, 0);
}

/// The generic `f32` code on six-vectors that do not need a robot: the
/// task error of a pose against itself is zero in `f32` too.
#[test]
fn so3_error_of_a_pose_against_itself_is_zero_in_f32() {
    let pose: RigidTransform<f32> = Ur5e.fk(&JointVector::repeat(0.3)).cast();
    assert_eq!(so3_error(&pose, &pose), Vector6::zeros());
}
