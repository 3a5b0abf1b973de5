//! Simulation, controllers and the circle, on the generated UR5e and Panda.
//!
//! The lecture's claims are asserted quantitatively: PD with exact ĝ drives
//! e → 0; with imperfect ĝ a steady-state error `K e = g − ĝ` remains; PID
//! removes it. Also: energy conservation of the unforced simulation, the
//! payload plant's dynamics identities, no allocation in a controller tick,
//! and the circle's IK and closed-loop tracking targets.
//!
//! The circle tests are release-only (`#[cfg_attr(debug_assertions, ignore)]`):
//! they simulate several thousand RK4 steps and solve 4001 IKs each.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::f64::consts::PI;

use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use symdyn_generated::{Panda, Ur5e};
use symdyn_runtime::control::{
    ComputedTorque, Controller, Gains, JointTarget, PdGravity, Pid, PidGains, Reference,
    ScaledGravity, WithPayload, predicted_steady_state_error,
};
use symdyn_runtime::ik::Task;
use symdyn_runtime::simulate::{Integrator, Quantity, SimConfig, SimError, Simulator, State};
use symdyn_runtime::trajectory::{
    CartesianPath, Circle, NullSpace, PathOptions, Plane, jacobian_dot, min_norm_rates, path_rates,
    pose_error, solve_path, tool_z_along_base_x,
};
use symdyn_runtime::{Dynamics, JointVector, Kinematics};

// ---------------------------------------------------------------------------
// A counting global allocator. The count is per thread, so tests running in
// parallel on other threads do not disturb the measurement.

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

/// Heap allocations made by `f` on this thread.
fn allocations<T>(f: impl FnOnce() -> T) -> (usize, T) {
    let before = ALLOCATIONS.with(Cell::get);
    let out = f();
    (ALLOCATIONS.with(Cell::get) - before, out)
}

// ---------------------------------------------------------------------------

fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

fn random_vec<const N: usize>(s: f64, rng: &mut ChaCha8Rng) -> JointVector<N> {
    JointVector::from_fn(|_, _| rng.random_range(-s..=s))
}

fn energy<const N: usize, R: Dynamics<N>>(r: &R, q: &JointVector<N>, qd: &JointVector<N>) -> f64 {
    r.kinetic_energy(q, qd) + r.potential_energy(q)
}

/// Max relative energy drift of unforced, undamped RK4 over `duration` s at
/// step `dt`, from the seeded random state `q ∈ [−π, π]ᴺ`, `q̇ ∈ [−1, 1]ᴺ`.
///
/// "Relative" is `max_t |E(t) − E(0)| / max_t KE(t)`: the drift against the
/// energy that actually moves. `|E(0)|` would be no scale at all, since the
/// potential energy's zero (the base height) is arbitrary: UR5e seed 2 has
/// `E(0) = 0.98 J` while 35 J of kinetic energy come and go.
fn energy_drift<const N: usize, R: Dynamics<N>>(
    plant: &R,
    seed: u64,
    duration: f64,
    dt: f64,
) -> f64 {
    let mut r = rng(seed);
    let q = random_vec::<N>(PI, &mut r);
    let qd = random_vec::<N>(1.0, &mut r);
    let e0 = energy(plant, &q, &qd);
    let cfg = SimConfig {
        dt,
        ..SimConfig::default()
    };
    let sim = Simulator::new(plant, cfg).unwrap();
    let mut zero = |_t: f64, _q: &JointVector<N>, _qd: &JointVector<N>| JointVector::<N>::zeros();
    let (mut de, mut ke_max) = (0.0f64, 0.0f64);
    let start = State { t: 0.0, q, qd };
    sim.run(start, duration, &mut zero, |s| {
        de = de.max((energy(plant, &s.q, &s.qd) - e0).abs());
        ke_max = ke_max.max(plant.kinetic_energy(&s.q, &s.qd));
    })
    .unwrap();
    assert!(ke_max > 1.0, "too little motion to measure: {ke_max} J");
    de / ke_max
}

/// The target: relative drift < 1e-6 over 5 s at 1 kHz with RK4, for
/// the first five seeds (not chosen). Over seeds 1–20 the UR5e's worst is
/// 1.2e-6 (seed 14; median ~2e-7): the falling arm whips its light wrist to
/// ~100 rad/s, where `ω·dt = 0.1` and RK4's truncation error shows. That it is
/// truncation and not a model inconsistency is
/// [`energy_drift_is_fourth_order_in_dt`]'s job.
#[test]
fn unforced_rk4_conserves_energy_ur5e() {
    for seed in 1..=5 {
        let d = energy_drift(&Ur5e, seed, 5.0, 1e-3);
        eprintln!("ur5e seed {seed}: relative energy drift over 5 s at 1 kHz = {d:.3e}");
        assert!(d < 1e-6, "drift {d:e}");
    }
}

#[test]
fn unforced_rk4_conserves_energy_panda() {
    for seed in 1..=5 {
        let d = energy_drift(&Panda, seed, 5.0, 1e-3);
        eprintln!("panda seed {seed}: relative energy drift over 5 s at 1 kHz = {d:.3e}");
        assert!(d < 1e-6, "drift {d:e}");
    }
}

/// RK4's energy error falls as dt⁴ (ratio 16 per halving) on the UR5e's worst
/// seed: the drift is integration error, and the dynamics conserve energy.
/// Over 2 s: over 5 s the chaotic motions at different steps part ways, and
/// their worst whips are no longer the same event.
#[test]
fn energy_drift_is_fourth_order_in_dt() {
    let d1 = energy_drift(&Ur5e, 14, 2.0, 1e-3);
    let d2 = energy_drift(&Ur5e, 14, 2.0, 5e-4);
    let d4 = energy_drift(&Ur5e, 14, 2.0, 2.5e-4);
    eprintln!("ur5e seed 14, 2 s: drift {d1:.3e} (1 kHz), {d2:.3e} (2 kHz), {d4:.3e} (4 kHz)");
    for ratio in [d1 / d2, d2 / d4] {
        assert!(
            ratio > 12.0 && ratio < 20.0,
            "not 4th order: {d1:e} {d2:e} {d4:e}"
        );
    }
}

/// The payload plant is a consistent Lagrangian system too: if its C or g were
/// inconsistent with M and U, energy would not be conserved.
///
/// At a 10 kHz step: a point mass has no rotational inertia, so with 2 kg on
/// the wrist-3 axis the light wrist 3 spins up to ~140 rad/s as the unforced
/// arm falls, and at 1 kHz RK4's truncation error is 2e-6–1e-4 (measured;
/// 1e-7–5e-7 at 2 kHz, ≤1e-10 at 10 kHz).
#[test]
fn unforced_payload_plant_conserves_energy() {
    let plant = WithPayload::new(Ur5e, 2.0);
    for seed in 1..=3 {
        let d = energy_drift(&plant, seed, 2.0, 1e-4);
        eprintln!(
            "ur5e + 2 kg payload seed {seed}: relative energy drift over 2 s at 10 kHz = {d:.3e}"
        );
        assert!(d < 1e-9, "drift {d:e}");
    }
    // Off the axis the payload couples into every wrist joint; the falling arm
    // then spins the wrist at ~500 rad/s, so check the convergence order.
    let offset = WithPayload::new(Ur5e, 2.0).with_offset(Vector3::new(0.02, -0.03, 0.1));
    let d1 = energy_drift(&offset, 7, 2.0, 2e-4);
    let d2 = energy_drift(&offset, 7, 2.0, 1e-4);
    let d4 = energy_drift(&offset, 7, 2.0, 5e-5);
    eprintln!(
        "ur5e + 2 kg payload at an offset, 2 s: drift {d1:.3e} (5 kHz), {d2:.3e} (10 kHz), {d4:.3e} (20 kHz)"
    );
    // Measured ratios ~35: the error is one whip event resolved better and
    // better; at least 4th order is what consistency requires.
    for ratio in [d1 / d2, d2 / d4] {
        assert!(
            ratio > 12.0,
            "not converging at 4th order: {d1:e} {d2:e} {d4:e}"
        );
    }
}

/// Semi-implicit Euler is first order: halving dt halves the error of the
/// final state against an accurate reference.
#[test]
fn semi_implicit_euler_is_first_order() {
    let plant = Ur5e;
    let mut r = rng(11);
    let q = random_vec::<6>(PI, &mut r);
    let qd = random_vec::<6>(1.0, &mut r);
    let zero = |_t: f64, _q: &JointVector<6>, _qd: &JointVector<6>| JointVector::<6>::zeros();
    let run = |integrator, dt| {
        let cfg = SimConfig {
            integrator,
            dt,
            ..SimConfig::default()
        };
        let sim = Simulator::new(&plant, cfg).unwrap();
        let mut zero = zero;
        sim.run(State { t: 0.0, q, qd }, 0.5, &mut zero, |_| {})
            .unwrap()
    };
    let reference = run(Integrator::Rk4, 1e-5);
    let e1 = (run(Integrator::SemiImplicitEuler, 1e-3).q - reference.q).amax();
    let e2 = (run(Integrator::SemiImplicitEuler, 5e-4).q - reference.q).amax();
    eprintln!("semi-implicit Euler, 0.5 s: |q − q_ref|∞ = {e1:.3e} (1 kHz), {e2:.3e} (2 kHz)");
    assert!(e1 / e2 > 1.6 && e1 / e2 < 2.5, "{e1:e} {e2:e}");
}

/// With viscous damping the energy balance is `E(T) − E(0) = −∫ q̇ᵀ B q̇ dt`.
#[test]
fn damping_dissipates_exactly_the_damping_work() {
    let plant = Ur5e;
    let mut r = rng(5);
    let q = random_vec::<6>(PI, &mut r);
    let qd = random_vec::<6>(1.0, &mut r);
    // Per joint, N·m·s/rad. Explicit integrators need b·dt/m_eff ≲ 2 for
    // stability: the UR5e's wrist 3 has m ≈ 3e-4 kg·m², so b = 2 there would
    // be unstable at 1 kHz (its time constant m/b = 0.15 ms < dt).
    let b = JointVector::<6>::from([2.0, 2.0, 1.0, 0.05, 0.02, 0.002]);
    let cfg = SimConfig {
        damping: b,
        ..SimConfig::default()
    };
    let sim = Simulator::new(&plant, cfg).unwrap();
    let mut zero = |_t: f64, _q: &JointVector<6>, _qd: &JointVector<6>| JointVector::<6>::zeros();
    let e0 = energy(&plant, &q, &qd);
    let mut last = e0;
    let (mut work, mut prev_power) = (0.0, None::<f64>);
    let end = sim
        .run(State { t: 0.0, q, qd }, 2.0, &mut zero, |s| {
            let e = energy(&plant, &s.q, &s.qd);
            assert!(
                e <= last + 1e-9,
                "energy rose at t = {}: {last} -> {e}",
                s.t
            );
            last = e;
            let power = s.qd.dot(&b.component_mul(&s.qd));
            if let Some(p) = prev_power {
                work += 0.5 * (p + power) * 1e-3; // trapezoid
            }
            prev_power = Some(power);
        })
        .unwrap();
    let e1 = energy(&plant, &end.q, &end.qd);
    eprintln!(
        "damping: E drop {:.6} J, damping work {:.6} J",
        e0 - e1,
        work
    );
    assert!(e0 - e1 > 1.0);
    assert!(
        ((e0 - e1) - work).abs() < 1e-4 * work,
        "{} vs {work}",
        e0 - e1
    );
}

#[test]
fn torque_limits_clamp_the_command() {
    let limit = JointVector::<6>::from([150.0, 150.0, 150.0, 28.0, 28.0, 28.0]);
    let cfg = SimConfig {
        torque_limit: Some(limit),
        ..SimConfig::default()
    };
    let sim = Simulator::new(&Ur5e, cfg).unwrap();
    let mut big = |_t: f64, _q: &JointVector<6>, _qd: &JointVector<6>| {
        JointVector::<6>::from([500.0, -500.0, 10.0, 100.0, -100.0, 1.0])
    };
    let samples = sim
        .record(State::at_rest(JointVector::zeros()), 0.01, &mut big)
        .unwrap();
    assert_eq!(samples.len(), 11);
    for s in &samples {
        assert_eq!(s.tau.as_slice(), &[150.0, -150.0, 10.0, 28.0, -28.0, 1.0]);
        assert_eq!(s.tau_command[0], 500.0);
    }
}

#[test]
fn divergence_and_non_finite_are_typed_errors() {
    let sim = Simulator::new(&Ur5e, SimConfig::default()).unwrap();
    // A huge torque on joint 5 spins the light wrist past the bound.
    let mut kick = |_t: f64, _q: &JointVector<6>, _qd: &JointVector<6>| {
        JointVector::<6>::from([0.0, 0.0, 0.0, 0.0, 0.0, 1e4])
    };
    let err = sim
        .run(State::at_rest(JointVector::zeros()), 1.0, &mut kick, |_| {})
        .unwrap_err();
    match err {
        SimError::Diverged { t, joint, .. } => {
            assert_eq!(joint, 5);
            assert!(t > 0.0 && t < 1.0);
        }
        e => panic!("expected divergence, got {e}"),
    }
    let msg = err.to_string();
    assert!(msg.contains("joint 5") && msg.contains("t = "), "{msg}");

    let mut nan = |t: f64, _q: &JointVector<6>, _qd: &JointVector<6>| {
        let mut tau = JointVector::<6>::zeros();
        if t > 0.0105 {
            tau[2] = f64::NAN;
        }
        tau
    };
    let err = sim
        .run(State::at_rest(JointVector::zeros()), 1.0, &mut nan, |_| {})
        .unwrap_err();
    assert!(
        matches!(err, SimError::NonFinite { joint: 2, quantity: Quantity::Torque, t, .. } if (t - 0.011).abs() < 1e-12),
        "{err:?}"
    );

    let bad = SimConfig::<6> {
        dt: 0.0,
        ..SimConfig::default()
    };
    assert!(matches!(
        Simulator::new(&Ur5e, bad),
        Err(SimError::InvalidConfig { name: "dt", .. })
    ));
}

/// Durations that would hang or abort are errors before any step or
/// allocation: a NaN or infinite run, a path of more samples than memory.
#[test]
fn impossible_durations_are_errors_not_hangs_or_aborts() {
    let sim = Simulator::new(&Ur5e, SimConfig::default()).unwrap();
    let mut zero = |_t: f64, _q: &JointVector<6>, _qd: &JointVector<6>| JointVector::<6>::zeros();
    for d in [f64::NAN, f64::INFINITY, -1.0] {
        let err = sim
            .run(State::at_rest(JointVector::zeros()), d, &mut zero, |_| {})
            .unwrap_err();
        assert!(
            matches!(
                err,
                SimError::InvalidConfig {
                    name: "duration",
                    ..
                }
            ),
            "{d}: {err:?}"
        );
        assert!(
            sim.record(State::at_rest(JointVector::zeros()), d, &mut zero)
                .is_err()
        );
    }
    let err = sim
        .record(State::at_rest(JointVector::zeros()), 1e15, &mut zero)
        .unwrap_err();
    assert!(
        matches!(
            err,
            SimError::InvalidConfig {
                name: "duration",
                ..
            }
        ),
        "{err:?}"
    );
    for period in [1e9, 1e30, f64::INFINITY] {
        let circle = Circle::default_task(period);
        let err = solve_path(
            &Ur5e,
            &circle,
            &JointVector::zeros(),
            &PathOptions::default(),
        )
        .unwrap_err();
        assert!(
            matches!(err, symdyn_runtime::trajectory::PathError::TooLong { .. }),
            "{period}: {err:?}"
        );
    }
}

// ---------------------------------------------------------------------------
// Payload plant and J̇.

#[test]
fn jacobian_dot_matches_finite_differences() {
    fn check<const N: usize, R: Kinematics<N>>(robot: &R, seed: u64) {
        let mut r = rng(seed);
        for _ in 0..20 {
            let q = random_vec::<N>(PI, &mut r);
            let qd = random_vec::<N>(2.0, &mut r);
            let h = 1e-6;
            let fd = (robot.jacobian(&(q + qd * h)) - robot.jacobian(&(q - qd * h))) / (2.0 * h);
            let jd = jacobian_dot(&robot.jacobian(&q), &qd);
            let err = (fd - jd).amax();
            assert!(err < 1e-7 * (1.0 + jd.amax()), "J̇ error {err:e}");
        }
    }
    check(&Ur5e, 1);
    check(&Panda, 2);
    check(&symdyn_generated::Awkward, 3);
}

#[test]
fn payload_plant_dynamics_identities() {
    let plant = WithPayload::new(Ur5e, 1.5).with_offset(Vector3::new(0.01, 0.02, 0.08));
    let mut r = rng(9);
    for _ in 0..20 {
        let q = random_vec::<6>(PI, &mut r);
        let qd = random_vec::<6>(2.0, &mut r);
        let qdd = random_vec::<6>(3.0, &mut r);
        let h = 1e-6;
        // g = ∂U/∂q.
        let g = plant.gravity(&q);
        let dudq = JointVector::<6>::from_fn(|i, _| {
            let mut e = JointVector::<6>::zeros();
            e[i] = h;
            (plant.potential_energy(&(q + e)) - plant.potential_energy(&(q - e))) / (2.0 * h)
        });
        assert!((g - dudq).amax() < 1e-7 * (1.0 + g.amax()), "g vs ∂U/∂q");
        // Ṁ = C + Cᵀ (Christoffel form).
        let mdot =
            (plant.mass_matrix(&(q + qd * h)) - plant.mass_matrix(&(q - qd * h))) / (2.0 * h);
        let c = plant.coriolis_matrix(&q, &qd);
        assert!(
            (mdot - c - c.transpose()).amax() < 1e-7 * (1.0 + mdot.amax()),
            "Ṁ = C + Cᵀ"
        );
        // ID = M q̈ + C q̇ + g, and FD inverts it.
        let m = plant.mass_matrix(&q);
        let tau = plant.inverse_dynamics(&q, &qd, &qdd);
        assert!((tau - (m * qdd + c * qd + g)).amax() < 1e-10 * (1.0 + tau.amax()));
        let back = plant.forward_dynamics(&q, &qd, &tau);
        assert!((back - qdd).amax() < 1e-9 * (1.0 + qdd.amax()));
        // KE = ½ q̇ᵀ M q̇.
        let ke = plant.kinetic_energy(&q, &qd);
        assert!((ke - 0.5 * qd.dot(&(m * qd))).abs() < 1e-12 * (1.0 + ke));
    }
    // Zero payload is the bare robot.
    let bare = WithPayload::new(Ur5e, 0.0);
    let q = random_vec::<6>(PI, &mut r);
    assert_eq!(bare.gravity(&q), Ur5e.gravity(&q));
}

#[test]
fn scaled_gravity_model() {
    let model = ScaledGravity::new(Ur5e, 0.8);
    let mut r = rng(4);
    let q = random_vec::<6>(PI, &mut r);
    let qd = random_vec::<6>(1.0, &mut r);
    let qdd = random_vec::<6>(1.0, &mut r);
    let g = Ur5e.gravity(&q);
    assert!((model.gravity(&q) - g * 0.8).amax() < 1e-12);
    let tau = model.inverse_dynamics(&q, &qd, &qdd);
    let expect = Ur5e.mass_matrix(&q) * qdd + Ur5e.coriolis_matrix(&q, &qd) * qd + g * 0.8;
    assert!((tau - expect).amax() < 1e-9 * (1.0 + tau.amax()));
    assert!((model.forward_dynamics(&q, &qd, &tau) - qdd).amax() < 1e-9);
}

// ---------------------------------------------------------------------------
// Holding a pose: the lecture's claims about gravity-compensated PD and PID.

/// The pose held in the regulation experiments: upper arm raised, elbow bent,
/// so gravity loads the shoulder and elbow strongly.
fn hold_pose() -> JointVector<6> {
    JointVector::from([0.0, -1.0, 1.2, -0.5, 1.2, 0.0])
}

fn start_pose() -> JointVector<6> {
    hold_pose() + JointVector::from([0.1, -0.1, 0.1, 0.1, -0.1, 0.1])
}

/// Natural frequency of the regulation experiments, rad/s. Stiff enough that
/// the steady-state errors stay small (≲ 0.03 rad), so the first-order
/// prediction `K⁻¹ Δg(q_d)` is accurate to a few %; the deviation is O(e)
/// (measured 6–7 % at ω = 20, 3 % at 30, 1 % at 50).
const OMEGA: f64 = 30.0;

/// The unmodelled payload of the mismatch experiments, kg (at the tool0 origin).
const PAYLOAD: f64 = 0.5;

/// PD gains: ω = 30 rad/s, ζ = 1 per joint, scaled by M_ii at the held pose.
fn pd_gains() -> Gains<6> {
    Gains::for_pose(&Ur5e, &hold_pose(), OMEGA, 1.0)
}

fn pid_gains() -> PidGains<6> {
    // Anti-windup: the integral may supply up to half the rated torque.
    let rated = JointVector::from([150.0, 150.0, 150.0, 28.0, 28.0, 28.0]);
    PidGains::from_mass_matrix(
        &Ur5e.mass_matrix(&hold_pose()),
        OMEGA,
        1.0,
        0.25,
        rated * 0.5,
    )
}

/// Runs `controller` on `plant` from `start_pose()` at rest for `duration` s;
/// returns the final state.
fn hold<P: Dynamics<6>, C: Controller<6>>(
    plant: &P,
    controller: &mut C,
    duration: f64,
) -> State<6> {
    let sim = Simulator::new(plant, SimConfig::default()).unwrap();
    sim.run(State::at_rest(start_pose()), duration, controller, |_| {})
        .unwrap()
}

#[test]
fn pd_with_exact_gravity_drives_error_to_zero() {
    let target = JointTarget::hold(hold_pose());
    let mut pd = PdGravity::new(&Ur5e, target, pd_gains());
    let end = hold(&Ur5e, &mut pd, 6.0);
    let e = (hold_pose() - end.q).amax();
    eprintln!(
        "PD exact ĝ: |e|∞ after 6 s = {e:.3e} rad, |q̇|∞ = {:.3e}",
        end.qd.amax()
    );
    assert!(e < 1e-6, "{e:e}");
}

/// The exact equilibrium of PD with imperfect compensation: `K e = Δg(q_d − e)`,
/// solved by fixed-point iteration (a contraction for stiff enough K).
fn pd_equilibrium<P: Dynamics<6>, M: Dynamics<6>>(
    plant: &P,
    model: &M,
    kp: &JointVector<6>,
) -> JointVector<6> {
    let qd = hold_pose();
    let mut e = JointVector::<6>::zeros();
    for _ in 0..200 {
        let q = qd - e;
        e = (plant.gravity(&q) - model.gravity(&q)).component_div(kp);
    }
    e
}

fn check_pd_steady_state<P: Dynamics<6>, M: Dynamics<6>>(label: &str, plant: &P, model: &M) {
    let gains = pd_gains();
    let target = JointTarget::hold(hold_pose());
    let mut pd = PdGravity::new(model, target, gains);
    let end = hold(plant, &mut pd, 8.0);
    let e = hold_pose() - end.q;
    let q_d = hold_pose();
    let predicted =
        predicted_steady_state_error(&gains.kp, &plant.gravity(&q_d), &model.gravity(&q_d));
    let exact = pd_equilibrium(plant, model, &gains.kp);
    let rel = (e - predicted).amax() / predicted.amax();
    eprintln!(
        "PD {label}: e_ss = {:.5?} rad\n   predicted K⁻¹Δg = {:.5?} (max deviation {:.2} % of |pred|∞)\n   exact fixed point deviation {:.2e}",
        e.as_slice(),
        predicted.as_slice(),
        100.0 * rel,
        (e - exact).amax()
    );
    // A steady-state error remains …
    assert!(
        e.amax() > 2e-3,
        "expected a visible steady-state error, got {:e}",
        e.amax()
    );
    // … at rest …
    assert!(end.qd.amax() < 1e-7);
    // … equal to the first-order prediction K⁻¹ Δg(q_d) within 5 % …
    assert!(rel < 0.05, "relative deviation from K⁻¹Δg: {rel}");
    // … and to the exact equilibrium K e = Δg(q_d − e) to simulation accuracy.
    assert!((e - exact).amax() < 1e-7, "{:e}", (e - exact).amax());
}

#[test]
fn pd_with_scaled_gravity_leaves_predicted_steady_state_error() {
    check_pd_steady_state("ĝ = 0.8 g", &Ur5e, &ScaledGravity::new(Ur5e, 0.8));
}

#[test]
fn pd_with_unmodelled_payload_leaves_predicted_steady_state_error() {
    check_pd_steady_state("0.5 kg payload", &WithPayload::new(Ur5e, PAYLOAD), &Ur5e);
}

fn check_pid_removes_error<P: Dynamics<6>, M: Dynamics<6>>(label: &str, plant: &P, model: &M) {
    let target = JointTarget::hold(hold_pose());
    let mut pid = Pid::new(model, target, pid_gains());
    let end = hold(plant, &mut pid, 10.0);
    let e = (hold_pose() - end.q).amax();
    eprintln!(
        "PID {label}: |e|∞ after 10 s = {e:.3e} rad, integral torque {:.3?}",
        pid.gains().ki.component_mul(pid.integral()).as_slice()
    );
    assert!(e < 1e-5, "{e:e}");
    // The integral carries exactly the gravity error at the end (at rest, e ≈ 0).
    let q = end.q;
    let dg = plant.gravity(&q) - model.gravity(&q);
    let integral_torque = pid.gains().ki.component_mul(pid.integral());
    assert!((integral_torque - dg).amax() < 1e-3 * (1.0 + dg.amax()));
}

#[test]
fn pid_removes_scaled_gravity_error() {
    check_pid_removes_error("ĝ = 0.8 g", &Ur5e, &ScaledGravity::new(Ur5e, 0.8));
}

#[test]
fn pid_removes_payload_error() {
    check_pid_removes_error("0.5 kg payload", &WithPayload::new(Ur5e, PAYLOAD), &Ur5e);
}

#[test]
fn pid_anti_windup_clamps_the_integral() {
    let model = ScaledGravity::new(Ur5e, 0.8);
    let mut gains = pid_gains();
    // Allow only 1 N·m of integral torque: less than the 0.2 g error on the
    // shoulder and elbow, so the integral saturates there and stays clamped.
    gains = PidGains::new(gains.pd, gains.ki, JointVector::repeat(1.0));
    let mut pid = Pid::new(&model, JointTarget::hold(hold_pose()), gains);
    let end = hold(&Ur5e, &mut pid, 8.0);
    let it = gains.ki.component_mul(pid.integral());
    assert!(it.amax() <= 1.0 + 1e-12, "{it:?}");
    // With the integral saturated at 1 N·m the residual is (Δg − 1 N·m)/K on those joints.
    let dg = Ur5e.gravity(&end.q) * 0.2;
    for j in 0..6 {
        if dg[j].abs() > 1.0 {
            let expect = (dg[j] - dg[j].signum()) / gains.pd.kp[j];
            let e = hold_pose()[j] - end.q[j];
            assert!(
                (e - expect).abs() < 1e-6 * (1.0 + expect.abs()),
                "joint {j}: {e} vs {expect}"
            );
        }
    }
}

#[test]
fn computed_torque_holds_and_predicts_its_mismatch_error() {
    let gains = Gains::from_natural_frequency(OMEGA, 1.0);
    let target = JointTarget::hold(hold_pose());
    let mut ct = ComputedTorque::new(&Ur5e, target, gains);
    let end = hold(&Ur5e, &mut ct, 6.0);
    let e = (hold_pose() - end.q).amax();
    eprintln!("CT exact model: |e|∞ after 6 s = {e:.3e}");
    assert!(e < 1e-6);
    // With a payload: at rest M̂ Kp e + ĝ = g  ⇒  e = Kp⁻¹ M̂⁻¹ (g − ĝ) (to first order).
    let plant = WithPayload::new(Ur5e, PAYLOAD);
    let mut ct = ComputedTorque::new(&Ur5e, target, gains);
    let end = hold(&plant, &mut ct, 8.0);
    let e = hold_pose() - end.q;
    let q = hold_pose();
    let pred = Ur5e
        .mass_matrix(&q)
        .cholesky()
        .unwrap()
        .solve(&(plant.gravity(&q) - Ur5e.gravity(&q)))
        .component_div(&gains.kp);
    let rel = (e - pred).amax() / pred.amax();
    eprintln!(
        "CT 0.5 kg payload: e_ss = {:.5?}, predicted {:.5?} ({:.2} %)",
        e.as_slice(),
        pred.as_slice(),
        100.0 * rel
    );
    assert!(rel < 0.05);
}

// ---------------------------------------------------------------------------
// No allocation in a controller tick or a simulation step.

#[test]
fn controller_tick_and_step_do_not_allocate() {
    let target = JointTarget::hold(hold_pose());
    let q = start_pose();
    let qd = JointVector::<6>::from([0.1, -0.2, 0.3, 0.0, 0.1, -0.1]);
    let mut pd = PdGravity::new(&Ur5e, target, pd_gains());
    let mut pid = Pid::new(&Ur5e, target, pid_gains());
    let mut ct = ComputedTorque::new(&Ur5e, target, Gains::from_natural_frequency(10.0, 1.0));
    // Warm up (thread-locals, lazy statics) outside the measurement.
    let _ = pd.torque(0.0, &q, &qd);
    let (n, tau) = allocations(|| pd.torque(0.001, &q, &qd));
    assert_eq!(n, 0, "PD + generated ĝ tick allocated {n} times");
    assert!(tau.iter().all(|x| x.is_finite()));
    let (n, _) = allocations(|| {
        pid.torque(0.0, &q, &qd);
        pid.torque(0.001, &q, &qd)
    });
    assert_eq!(n, 0, "PID tick allocated");
    let (n, _) = allocations(|| ct.torque(0.001, &q, &qd));
    assert_eq!(n, 0, "computed-torque tick allocated");

    let sim = Simulator::new(&Ur5e, SimConfig::default()).unwrap();
    let mut state = State { t: 0.0, q, qd };
    let (n, r) = allocations(|| sim.step(&mut state, &tau));
    assert_eq!(n, 0, "RK4 step allocated");
    r.unwrap();
    // A whole run with an observer that keeps only a running maximum.
    let mut peak = 0.0f64;
    let (n, r) = allocations(|| {
        sim.run(State::at_rest(start_pose()), 0.5, &mut pd, |s| {
            peak = peak.max(s.tau.amax())
        })
    });
    assert_eq!(n, 0, "Simulator::run allocated");
    r.unwrap();
    // The payload plant (FK + Jacobian + Cholesky, all fixed-size) too.
    let plant = WithPayload::new(Ur5e, 1.0);
    let (n, _) = allocations(|| plant.forward_dynamics(&q, &qd, &tau));
    assert_eq!(n, 0, "payload forward dynamics allocated");
    // The counter works: a Vec allocates.
    let (n, _) = allocations(|| std::hint::black_box(vec![1u8; 16]));
    assert_eq!(n, 1);
}

// ---------------------------------------------------------------------------
// The circle (lecture practice 3).

/// The UR5e seed for the lecture circle: the lecture's IK example seed
/// `q⁽⁰⁾ = [0, π/6, −2π/3, 0, −π/2, 0]` (for the REP-103 base frame).
fn ur5e_seed() -> JointVector<6> {
    JointVector::from([0.0, PI / 6.0, -2.0 * PI / 3.0, 0.0, -PI / 2.0, 0.0])
}

#[test]
fn tool_z_along_base_x_is_zyz_0_90_0() {
    let r = symdyn_runtime::so3::zyz_to_matrix(0.0, PI / 2.0, 0.0);
    assert!((r - tool_z_along_base_x()).amax() < 1e-15);
    // Tool z along base +x.
    assert_eq!(tool_z_along_base_x().column(2).into_owned(), Vector3::x());
}

#[test]
fn circle_geometry_and_timing() {
    let c = Circle::default_task(4.0);
    assert_eq!(c.u, Vector3::y());
    assert_eq!(c.v, Vector3::z());
    let n = 4000;
    for k in 0..=n {
        let t = 4.0 * k as f64 / n as f64;
        let s = c.sample(t);
        assert!(c.distance(&s.position) < 1e-15);
        assert!((s.position.x - 0.4).abs() < 1e-15);
        // Velocity and acceleration are the derivatives of the position.
        let h = 1e-5;
        let v_fd = (c.sample(t + h).position - c.sample(t - h).position) / (2.0 * h);
        if t > h && t < 4.0 - h {
            assert!((v_fd - s.velocity.fixed_rows::<3>(0)).amax() < 1e-8);
            let a_fd = (c.sample(t + h).velocity - c.sample(t - h).velocity) / (2.0 * h);
            assert!((a_fd - s.acceleration).amax() < 1e-6);
        }
    }
    // At rest at both ends, and back where it started.
    assert_eq!(c.sample(0.0).velocity.norm(), 0.0);
    assert_eq!(c.sample(4.0).velocity.norm(), 0.0);
    assert_eq!(c.sample(0.0).acceleration.norm(), 0.0);
    assert!((c.sample(4.0).position - c.sample(0.0).position).norm() < 1e-15);
    // The other planes.
    let xy = Circle::new(c.center, 0.1, c.rotation, Plane::Xy, 4.0);
    assert!((xy.sample(1.0).position.z - 0.4).abs() < 1e-15);
}

#[cfg_attr(debug_assertions, ignore = "release only: 4001 IK solves")]
#[test]
fn circle_ik_path_meets_targets() {
    let c = Circle::default_task(4.0);
    let path = solve_path(&Ur5e, &c, &ur5e_seed(), &PathOptions::default()).unwrap();
    assert_eq!(path.len(), 4001);
    let (mut dev, mut ori) = (0.0f64, 0.0f64);
    for (k, q) in path.q.iter().enumerate() {
        let target = c.sample(path.time(k));
        let pose = Ur5e.fk(q);
        let (_, ep, eo) = pose_error(&pose, &target.pose());
        dev = dev.max(c.distance(&pose.translation)).max(ep);
        ori = ori.max(eo);
    }
    let warm_max = path.iterations.iter().skip(1).max().copied().unwrap_or(0);
    eprintln!(
        "circle IK: max deviation {dev:.3e} m, max orientation error {ori:.3e} rad, \
         iterations first {} / warm max {warm_max}, max joint step {:.4} rad",
        path.iterations[0],
        path.max_joint_step()
    );
    assert!(dev < 1e-6 && ori < 1e-6);
    assert!(path.max_joint_step() < 2e-3, "joint path not continuous");
    // q̇ = J⁺ẋ and q̈ are the derivatives of the IK path (central differences
    // agree to O(dt²)).
    let dt = path.dt;
    let mut vel_err = 0.0f64;
    let mut acc_err = 0.0f64;
    for k in 1..path.len() - 1 {
        let v_fd = (path.q[k + 1] - path.q[k - 1]) / (2.0 * dt);
        let a_fd = (path.q[k + 1] - path.q[k] * 2.0 + path.q[k - 1]) / (dt * dt);
        vel_err = vel_err.max((v_fd - path.qd[k]).amax());
        acc_err = acc_err.max((a_fd - path.qdd[k]).amax());
    }
    let vmax = path.qd.iter().map(|v| v.amax()).fold(0.0, f64::max);
    let amax = path.qdd.iter().map(|v| v.amax()).fold(0.0, f64::max);
    eprintln!(
        "  |q̇|max {vmax:.3} rad/s, |q̈|max {amax:.3} rad/s², q̇ vs central differences {vel_err:.2e}, q̈ {acc_err:.2e}"
    );
    assert!(vel_err < 1e-5 * vmax && acc_err < 1e-3 * amax);
    // Starts and ends at rest.
    assert!(path.qd[0].amax() < 1e-12 && path.qd[path.len() - 1].amax() < 1e-12);
}

/// Closed-loop tracking of the IK path; returns (max, RMS) tip tracking error, m.
fn track<C: Controller<6>>(c: &Circle, start: JointVector<6>, controller: &mut C) -> (f64, f64) {
    let plant = Ur5e;
    let sim = Simulator::new(&plant, SimConfig::default()).unwrap();
    let (mut max, mut sum, mut n) = (0.0f64, 0.0, 0usize);
    sim.run(State::at_rest(start), c.period, controller, |s| {
        let p = plant.fk(&s.q).translation;
        let e = (p - c.sample(s.t).position).norm();
        max = max.max(e);
        sum += e * e;
        n += 1;
    })
    .unwrap();
    (max, (sum / n as f64).sqrt())
}

#[cfg_attr(
    debug_assertions,
    ignore = "release only: IK path and 4000 RK4 steps per controller"
)]
#[test]
fn circle_closed_loop_tracking() {
    let c = Circle::default_task(4.0);
    let path = solve_path(&Ur5e, &c, &ur5e_seed(), &PathOptions::default()).unwrap();
    // The default: computed torque with feed-forward, ω = 20 rad/s, ζ = 1.
    let mut ct = ComputedTorque::new(&Ur5e, &path, Gains::from_natural_frequency(20.0, 1.0));
    let (max, rms) = track(&c, path.q[0], &mut ct);
    eprintln!("circle CT: max tracking error {max:.3e} m, RMS {rms:.3e} m");
    assert!(max < 1e-3, "{max}");
    // CT with an exact model tracks to integration accuracy, far below 1 mm.
    assert!(max < 1e-5, "{max}");
    // PD + ĝ and PID have no acceleration feed-forward; they lag but stay close.
    let q0 = path.q[0];
    let mut pd = PdGravity::new(&Ur5e, &path, Gains::for_pose(&Ur5e, &q0, 20.0, 1.0));
    let (pd_max, pd_rms) = track(&c, path.q[0], &mut pd);
    let rated = JointVector::from([150.0, 150.0, 150.0, 28.0, 28.0, 28.0]);
    let mut pid = Pid::new(
        &Ur5e,
        &path,
        PidGains::from_mass_matrix(&Ur5e.mass_matrix(&q0), 20.0, 1.0, 0.25, rated * 0.5),
    );
    let (pid_max, pid_rms) = track(&c, path.q[0], &mut pid);
    eprintln!(
        "circle PD+ĝ: max {pd_max:.3e} m, RMS {pd_rms:.3e} m; PID: max {pid_max:.3e} m, RMS {pid_rms:.3e} m"
    );
    assert!(pd_max > max && pd_max < 0.05);
    assert!(pid_max < 0.05);
}

#[test]
fn joint_path_reference_interpolates() {
    // A path with analytic q(t) = sin t per joint, sampled at 1 ms: the
    // cubic Hermite interpolant is accurate to h⁴/384 in q and O(h³) in q̇;
    // q̈ is linear, to h²/8.
    let dt = 1e-3;
    let n = 1001;
    let path = symdyn_runtime::trajectory::JointPath::<6> {
        dt,
        q: (0..n)
            .map(|k| JointVector::repeat((k as f64 * dt).sin()))
            .collect(),
        qd: (0..n)
            .map(|k| JointVector::repeat((k as f64 * dt).cos()))
            .collect(),
        qdd: (0..n)
            .map(|k| JointVector::repeat(-(k as f64 * dt).sin()))
            .collect(),
        iterations: vec![0; n],
        position_error: vec![0.0; n],
        orientation_error: vec![0.0; n],
    };
    for k in 0..300 {
        let t = 0.00337 * k as f64;
        let r = path.at(t);
        assert!((r.q[0] - t.min(1.0).sin()).abs() < 1e-14);
        if t < 1.0 {
            assert!((r.qd[0] - t.cos()).abs() < 1e-9);
            assert!((r.qdd[0] + t.sin()).abs() < 2e-7);
        }
    }
    assert_eq!(path.at(0.5).q, path.q[500]);
}

#[test]
fn too_few_joints_is_an_error() {
    let c = Circle::default_task(4.0);
    let err = solve_path(
        &symdyn_generated::Planar2r,
        &c,
        &JointVector::<2>::zeros(),
        &PathOptions::default(),
    )
    .unwrap_err();
    assert!(
        err.to_string()
            .contains("the tip has 2 joints on its path, fewer than the 6 constraints"),
        "{err}"
    );
}

/// `path_rates`' q̈ is the time derivative of its q̇ along the motion, with
/// the null-space term (Panda, full pose and position only) and for the
/// pointing task of a 5-joint arm (hobby5, whose task Jacobian is rank
/// deficient: the roll joint turns the tool about its own axis), at samples
/// of solved paths: central differences of the velocity field `q̇(q, t)`
/// along the flow, step 1e-6 s (truncation ~1e-12 · q⁗, rounding
/// ~1e-16 / 1e-6 relative: 1e-6 relative is ample). Also the path itself: its
/// q̇ matches central differences of q to O(dt²) (halving dt quarters it).
#[cfg_attr(debug_assertions, ignore = "release only: three IK paths")]
#[test]
fn path_rates_are_consistent_with_null_space_and_tasks() {
    fn check<const N: usize, R: Kinematics<N>>(
        robot: &R,
        circle: &Circle,
        seed: JointVector<N>,
        task: Task,
        expect_null: bool,
    ) {
        let opts = PathOptions {
            task,
            ..PathOptions::default()
        };
        let path = solve_path(robot, circle, &seed, &opts).unwrap();
        let (lo, hi) = (robot.q_min(), robot.q_max());
        let null_at = |t: f64| NullSpace {
            gain: opts.null_space_gain,
            lower: lo,
            upper: hi,
            progress: circle.progress(t),
        };
        let mut null_part = 0.0f64;
        for k in (100..path.len() - 100).step_by(197) {
            let t = path.time(k);
            let q = path.q[k];
            let field = |s: f64, qd: &JointVector<N>| {
                let qs = q + qd * s;
                let (pose, j) = robot.fk_jacobian(&qs);
                let n = null_at(t + s);
                path_rates(
                    &task,
                    &qs,
                    &pose,
                    &j,
                    &circle.sample(t + s),
                    expect_null.then_some(&n),
                )
                .unwrap()
            };
            let (qd, qdd) = field(0.0, &JointVector::zeros());
            assert!(
                (qd - path.qd[k]).amax() < 1e-12,
                "the path's q̇ is path_rates'"
            );
            let h = 1e-6;
            let fd = (field(h, &qd).0 - field(-h, &qd).0) / (2.0 * h);
            assert!(
                (fd - qdd).amax() < 1e-6 * (1.0 + qdd.amax()),
                "t = {t}: q̈ vs d/dt q̇: {:e} (|q̈| {:e})",
                (fd - qdd).amax(),
                qdd.amax()
            );
            if expect_null {
                let (pose, j) = robot.fk_jacobian(&q);
                let plain = path_rates(&task, &q, &pose, &j, &circle.sample(t), None).unwrap();
                null_part = null_part.max((plain.0 - qd).amax());
            }
        }
        if expect_null {
            assert!(
                null_part > 1e-4,
                "the null-space motion is there: {null_part:e}"
            );
        }
        // The sampled path against its q̇, at dt and dt/2, with IK tolerances
        // of 1e-13 (at 1e-10 the joint noise over 2·dt, ~1e-6 rad/s, hides the
        // O(dt²) truncation of a slow path).
        let tight = symdyn_runtime::ik::Tolerances {
            position: 1e-13,
            orientation: 1e-13,
        };
        let mismatch = |dt: f64| {
            let o = PathOptions {
                dt,
                tolerances: tight,
                ..opts
            };
            let p = solve_path(robot, circle, &seed, &o).unwrap();
            (1..p.len() - 1)
                .map(|k| ((p.q[k + 1] - p.q[k - 1]) / (2.0 * dt) - p.qd[k]).amax())
                .fold(0.0, f64::max)
        };
        let (m1, m2) = (mismatch(1e-3), mismatch(5e-4));
        eprintln!("q̇ vs differences of q: {m1:.2e} (1 ms), {m2:.2e} (0.5 ms)");
        assert!(m1 < 1e-4 && m2 < 0.4 * m1, "{m1:e} {m2:e}");
    }
    let ready = JointVector::<7>::from([
        0.0,
        -PI / 4.0,
        0.0,
        -3.0 * PI / 4.0,
        0.0,
        PI / 2.0,
        PI / 4.0,
    ]);
    // The nearest circle to the lecture's that the Panda can draw (`symdyn circle --robot panda`).
    let mut panda_circle = Circle::default_task(4.0);
    panda_circle.center = Vector3::new(0.35, -0.05, 0.5);
    check(&Panda, &panda_circle, ready, Task::Pose, true);
    check(
        &Panda,
        &Circle::default_task(4.0),
        ready,
        Task::Position,
        true,
    );
    let down = symdyn_runtime::so3::zyz_to_matrix(0.0, PI, 0.0);
    let table = Circle::new(Vector3::new(0.145, 0.0, 0.1), 0.03, down, Plane::Xy, 4.0);
    let mid = JointVector::<6>::from([0.0, 0.0, 0.4, 0.0, 0.0, 0.45]);
    check(
        &symdyn_generated::Hobby5,
        &table,
        mid,
        Task::PositionAxis(Vector3::z()),
        false,
    );
}

/// `min_norm_rates`' q̈ is the time derivative of `q̇ = J⁺(q) ẋ` along the motion,
/// for the redundant Panda (where the minimum-norm acceleration is not) and the UR5e.
#[test]
fn min_norm_acceleration_is_the_derivative_of_the_min_norm_velocity() {
    fn check<const N: usize, R: Kinematics<N>>(robot: &R, seed: u64) -> f64 {
        let mut r = rng(seed);
        let mut worst_null = 0.0f64;
        let mut tested = 0;
        while tested < 20 {
            let q = random_vec::<N>(PI, &mut r);
            // Away from singularities (σ_min(J) > 0.02): there J⁺ varies so fast
            // that no difference quotient is accurate (the identity itself is
            // algebraic and holds everywhere J Jᵀ is invertible).
            let j = robot.jacobian(&q);
            if (j * j.transpose()).symmetric_eigenvalues().min() < 0.02f64.powi(2) {
                continue;
            }
            tested += 1;
            let xd = nalgebra::Vector6::from_fn(|_, _| r.random_range(-0.3..0.3));
            let xdd = nalgebra::Vector6::from_fn(|_, _| r.random_range(-1.0..1.0));
            let (qd, qdd) = min_norm_rates(&j, &xd, &xdd).unwrap();
            let h = 1e-6;
            let vel = |s: f64| {
                min_norm_rates(&robot.jacobian(&(q + qd * s)), &(xd + xdd * s), &xdd)
                    .unwrap()
                    .0
            };
            let fd = (vel(h) - vel(-h)) / (2.0 * h);
            assert!(
                (fd - qdd).amax() < 1e-6 * (1.0 + qdd.amax()),
                "q̈ vs d/dt(J⁺ẋ): {:e}",
                (fd - qdd).amax()
            );
            // The minimum-norm acceleration alone differs by the null-space term.
            let jd = jacobian_dot(&j, &qd);
            let jjt = j * j.transpose();
            let row = j.transpose() * jjt.cholesky().unwrap().solve(&(xdd - jd * qd));
            worst_null = worst_null.max((qdd - row).amax());
        }
        worst_null
    }
    let null_panda = check(&Panda, 21);
    let null_ur5e = check(&Ur5e, 22);
    assert!(
        null_panda > 1e-3,
        "the redundant arm has a null-space term: {null_panda:e}"
    );
    assert!(null_ur5e < 1e-8, "a square J has none: {null_ur5e:e}");
}

/// A redundant arm: the Panda draws a horizontal circle with the tool pointing
/// down (the lecture's circle, tool along +x at (0.4, 0, 0.4), is out of its
/// reach within the joint limits, see `circle` in the CLI). The joint path is
/// continuous, consistent with its q̇ to O(dt²), and tracked to < 1 mm.
#[cfg_attr(debug_assertions, ignore = "release only: IK path and 4000 RK4 steps")]
#[test]
fn redundant_panda_circle() {
    let rot = symdyn_runtime::so3::zyz_to_matrix(0.0, PI, 0.0);
    let circle = Circle::new(
        Vector3::new(0.5, 0.0, 0.4),
        0.1,
        rot,
        Plane::NormalToTool,
        4.0,
    );
    let seed = JointVector::<7>::from([
        0.0,
        -PI / 4.0,
        0.0,
        -3.0 * PI / 4.0,
        0.0,
        PI / 2.0,
        PI / 4.0,
    ]);
    let mismatch = |dt: f64| {
        let p = solve_path(
            &Panda,
            &circle,
            &seed,
            &PathOptions {
                dt,
                // The joint noise of 1e-10 IK tolerances over 2·dt (~1e-7
                // rad/s) would blur the O(dt²) ratio at 0.5 ms.
                tolerances: symdyn_runtime::ik::Tolerances {
                    position: 1e-13,
                    orientation: 1e-13,
                },
                ..PathOptions::default()
            },
        )
        .unwrap();
        let mut m = 0.0f64;
        for k in 1..p.len() - 1 {
            m = m.max(((p.q[k + 1] - p.q[k - 1]) / (2.0 * dt) - p.qd[k]).amax());
        }
        (m, p)
    };
    let (m1, path) = mismatch(1e-3);
    let (m2, _) = mismatch(5e-4);
    eprintln!(
        "panda circle: q̇ vs central differences {m1:.2e} (1 ms), {m2:.2e} (0.5 ms); max joint step {:.4}",
        path.max_joint_step()
    );
    assert!(m1 / m2 > 3.5 && m1 / m2 < 4.5, "not O(dt²): {m1:e} {m2:e}");
    let mut ct = ComputedTorque::new(&Panda, &path, Gains::from_natural_frequency(20.0, 1.0));
    let sim = Simulator::new(&Panda, SimConfig::default()).unwrap();
    let mut max = 0.0f64;
    sim.run(State::at_rest(path.q[0]), 4.0, &mut ct, |s| {
        max = max.max((Panda.fk(&s.q).translation - circle.sample(s.t).position).norm());
    })
    .unwrap();
    eprintln!("panda circle CT: max tracking error {max:.3e} m");
    assert!(max < 1e-3);
}

// The cost of a tick and of a step is measured by `cargo bench --bench control`.
