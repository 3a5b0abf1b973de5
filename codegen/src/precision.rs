//! How accurate a module emitted in `f32` is: its functions in single
//! precision against the same functions in double precision, on random
//! states of a robot (`symdyn precision` prints the study of the bundled
//! robots).
//!
//! Both evaluations run the function's [`Tape`], which does the emitted
//! code's operations in the emitted order (bit-identical to a compiled `f32`
//! module, which the tests check), so the study measures what a controller
//! running the `f32` module computes, on robots that are never compiled.
//!
//! The arguments are drawn in `f64`, rounded to `f32`, and both evaluations
//! get the rounded values: the errors are those of the arithmetic, not of
//! representing the inputs (an angle in `f32` is itself off by up to
//! `6·10⁻⁸ |q|`, which moves a tip 1 m away by as much in metres).
//!
//! States: positions uniform within the joint limits (±π where a joint has
//! none; a floating base anywhere in the unit cube with a uniformly random
//! orientation); velocities and accelerations uniform in `[−1, 1]` per
//! coordinate; the torque of forward dynamics is `ID(q, q̇, q̈)` in `f64`, so
//! that `q̈` is of order one. One state in five is near a singular
//! configuration of an arm: each revolute joint, with probability ½, sits
//! within `10⁻⁴` rad of 0, ±π/2 or π (aligned axes, a stretched or folded
//! elbow), where the Jacobian loses rank and `M` is worst conditioned.
//!
//! Errors: the tip position in metres (`‖Δp‖`) and rotation in radians (the
//! angle of `R₃₂ᵀ R₆₄`); the Jacobian, `M`, `g`, inverse and forward dynamics
//! normwise relative (`‖Δx‖ / ‖x‖`, Frobenius for matrices). Gravity is left
//! out where it vanishes identically (a planar arm in the horizontal plane).

use nalgebra::DMatrix;
use symdyn_model::{JointKind, Model};

use crate::error::GenerateError;
use crate::functions::Function;
use crate::generate::{Options, lower};
use crate::tape::Tape;

/// The functions of a study, on one robot.
pub struct Study {
    tip: String,
    nq: usize,
    nv: usize,
    /// Per coordinate of `q`: its joint's range for sampling (`None` for a
    /// floating base's coordinates), and whether it is a revolute angle.
    coords: Vec<Coordinate>,
    floating: bool,
    fk: Tape,
    jacobian: Tape,
    mass_matrix: Tape,
    gravity: Tape,
    inverse_dynamics: Tape,
    forward_dynamics: Tape,
}

#[derive(Clone, Copy, Debug)]
struct Coordinate {
    lower: f64,
    upper: f64,
    revolute: bool,
}

/// The errors of `f32` against `f64` at one state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StateErrors {
    /// Whether the state was drawn near a singular configuration.
    pub near_singular: bool,
    /// Tip position, metres.
    pub fk_position: f64,
    /// Tip rotation, radians.
    pub fk_rotation: f64,
    /// Jacobian, relative (Frobenius).
    pub jacobian: f64,
    /// Mass matrix, relative (Frobenius).
    pub mass_matrix: f64,
    /// Gravity, relative; `None` where `g` vanishes identically.
    pub gravity: Option<f64>,
    /// Inverse dynamics, relative.
    pub inverse_dynamics: f64,
    /// Forward dynamics, relative.
    pub forward_dynamics: f64,
    /// The condition number of `M` (2-norm, from its eigenvalues in `f64`).
    pub cond_mass_matrix: f64,
}

/// A SplitMix64 stream: `k`-th state of a study from `(seed, k)` alone, so
/// that states can be drawn in any order or in parallel.
struct Stream(u64);

impl Stream {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `[0, 1)`.
    fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn between(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

fn relative(a: &[f32], b: &[f64]) -> f64 {
    let d: Vec<f64> = a.iter().zip(b).map(|(&x, &y)| x as f64 - y).collect();
    norm(&d) / norm(b)
}

impl Study {
    /// Lowers the functions of the study for `model` (a fixed or floating
    /// base), for the tip `tip`, or by default the leaf with the most joints
    /// between it and the root (the first such in model order): the longest
    /// chain, whose kinematics accumulate the most rounding.
    ///
    /// # Errors
    /// What the generator refuses of the model, an unknown tip.
    pub fn new(model: &Model, tip: Option<&str>) -> Result<Study, GenerateError> {
        let tip = match tip {
            Some(t) => t.to_string(),
            None => model
                .links
                .iter()
                .filter(|l| l.is_leaf)
                .filter_map(|l| Some((l, model.path_to(l.body?).len())))
                .fold(
                    None,
                    |best: Option<(&symdyn_model::LinkFrame, usize)>, (l, d)| match best {
                        Some((_, bd)) if bd >= d => best,
                        _ => Some((l, d)),
                    },
                )
                .map(|(l, _)| l.link.clone())
                .unwrap_or_default(),
        };
        let opts = Options {
            tips: vec![tip.clone()],
            // Only the functions studied: the n³ ones take longest to build.
            skip: vec![
                Function::FkJacobian,
                Function::Christoffel,
                Function::CoriolisMatrix,
                Function::KineticEnergy,
                Function::PotentialEnergy,
                Function::CentroidalMomentumMatrix,
            ],
            ..Options::default()
        };
        let lowered = lower(model, &opts)?;
        let tape = |name: &str| {
            lowered
                .tape(name, opts.fast_trig)
                .expect("a default function")
        };
        let coords = model
            .independent_joints()
            .flat_map(|j| {
                let c = match j.kind {
                    JointKind::FreeFlyer => None,
                    JointKind::Prismatic => Some(Coordinate {
                        lower: if j.lower.is_finite() { j.lower } else { -1.0 },
                        upper: if j.upper.is_finite() { j.upper } else { 1.0 },
                        revolute: false,
                    }),
                    _ => Some(Coordinate {
                        lower: j.lower.max(-std::f64::consts::PI),
                        upper: j.upper.min(std::f64::consts::PI),
                        revolute: true,
                    }),
                };
                let n = j.kind.nq();
                std::iter::repeat_n(
                    c.unwrap_or(Coordinate {
                        lower: f64::NAN,
                        upper: f64::NAN,
                        revolute: false,
                    }),
                    n,
                )
            })
            .collect();
        Ok(Study {
            tip,
            nq: model.nq(),
            nv: model.nv(),
            coords,
            floating: model.is_floating(),
            fk: tape("fk"),
            jacobian: tape("jacobian"),
            mass_matrix: tape("mass_matrix"),
            gravity: tape("gravity"),
            inverse_dynamics: tape("inverse_dynamics"),
            forward_dynamics: tape("forward_dynamics"),
        })
    }

    /// Operations of the studied functions (tape lengths):
    /// `[fk, jacobian, mass_matrix, gravity, inverse_dynamics, forward_dynamics]`.
    pub fn sizes(&self) -> [usize; 6] {
        [
            self.fk.len(),
            self.jacobian.len(),
            self.mass_matrix.len(),
            self.gravity.len(),
            self.inverse_dynamics.len(),
            self.forward_dynamics.len(),
        ]
    }

    /// State `k` of the study seeded `seed`, already rounded to `f32`:
    /// `(q, q̇, q̈, near_singular)`.
    pub fn state(&self, seed: u64, k: u64) -> (Vec<f64>, Vec<f64>, Vec<f64>, bool) {
        let mut r = Stream(seed ^ k.wrapping_mul(0xD1B5_4A32_D192_ED03));
        let near_singular = r.uniform() < 0.2;
        let mut q = vec![0.0; self.nq];
        let mut i = 0;
        while i < self.nq {
            let c = self.coords[i];
            if c.lower.is_nan() {
                // A free-flyer: position in the unit cube, uniform rotation (Shoemake).
                for x in &mut q[i..i + 3] {
                    *x = r.between(-1.0, 1.0);
                }
                let (u1, u2, u3) = (r.uniform(), r.uniform(), r.uniform());
                let tau = 2.0 * std::f64::consts::PI;
                let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
                q[i + 3..i + 7].copy_from_slice(&[
                    a * (tau * u2).sin(),
                    a * (tau * u2).cos(),
                    b * (tau * u3).sin(),
                    b * (tau * u3).cos(),
                ]);
                i += 7;
                continue;
            }
            q[i] = r.between(c.lower, c.upper);
            if near_singular && c.revolute && r.uniform() < 0.5 {
                let specials = [
                    0.0,
                    std::f64::consts::FRAC_PI_2,
                    -std::f64::consts::FRAC_PI_2,
                ];
                let target = specials[(r.next() % 3) as usize] + r.between(-1e-4, 1e-4);
                q[i] = target.clamp(c.lower, c.upper);
            }
            i += 1;
        }
        let v: Vec<f64> = (0..self.nv).map(|_| r.between(-1.0, 1.0)).collect();
        let a: Vec<f64> = (0..self.nv).map(|_| r.between(-1.0, 1.0)).collect();
        let round = |x: Vec<f64>| x.into_iter().map(|v| v as f32 as f64).collect::<Vec<_>>();
        (round(q), round(v), round(a), near_singular)
    }

    /// The errors of `f32` against `f64` at state `k` of the study seeded `seed`.
    pub fn errors(&self, seed: u64, k: u64) -> StateErrors {
        let (q, v, a, near_singular) = self.state(seed, k);
        let narrow = |x: &[f64]| x.iter().map(|&v| v as f32).collect::<Vec<f32>>();
        let (q32, v32, a32) = (narrow(&q), narrow(&v), narrow(&a));
        let mut s64 = Vec::new();
        let mut s32 = Vec::new();
        let mut run = |tape: &Tape, args64: &[&[f64]], args32: &[&[f32]]| {
            let (mut o64, mut o32) = (Vec::new(), Vec::new());
            tape.eval::<f64>(args64, &mut s64, &mut o64);
            tape.eval::<f32>(args32, &mut s32, &mut o32);
            (o64, o32)
        };
        let (fk64, fk32) = run(&self.fk, &[&q], &[&q32]);
        let p_err = norm(&[0, 1, 2].map(|r| fk32[r * 4 + 3] as f64 - fk64[r * 4 + 3]));
        // sin of the angle of R32ᵀ R64 from its skew part (accurate for small angles).
        let rot = |m: &[f64], r: usize, c: usize| m[r * 4 + c];
        let fk32w: Vec<f64> = fk32.iter().map(|&x| x as f64).collect();
        let mut rel_rot = [[0.0; 3]; 3];
        for (i, row) in rel_rot.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = (0..3).map(|k| rot(&fk32w, k, i) * rot(&fk64, k, j)).sum();
            }
        }
        let skew = [
            rel_rot[2][1] - rel_rot[1][2],
            rel_rot[0][2] - rel_rot[2][0],
            rel_rot[1][0] - rel_rot[0][1],
        ];
        let r_err = (0.5 * norm(&skew)).min(1.0).asin();
        let (j64, j32) = run(&self.jacobian, &[&q], &[&q32]);
        let (m64, m32) = run(&self.mass_matrix, &[&q], &[&q32]);
        let (g64, g32) = run(&self.gravity, &[&q], &[&q32]);
        let (id64, id32) = run(&self.inverse_dynamics, &[&q, &v, &a], &[&q32, &v32, &a32]);
        let tau: Vec<f64> = id64.iter().map(|&x| x as f32 as f64).collect();
        let tau32 = narrow(&tau);
        let (fd64, fd32) = run(
            &self.forward_dynamics,
            &[&q, &v, &tau],
            &[&q32, &v32, &tau32],
        );
        let gravity = (!self.gravity.is_empty() && norm(&g64) > 0.0).then(|| relative(&g32, &g64));
        StateErrors {
            near_singular,
            fk_position: p_err,
            fk_rotation: r_err,
            jacobian: relative(&j32, &j64),
            mass_matrix: relative(&m32, &m64),
            gravity,
            inverse_dynamics: relative(&id32, &id64),
            forward_dynamics: relative(&fd32, &fd64),
            cond_mass_matrix: condition(&m64, self.nv),
        }
    }

    /// Whether the model has a floating base.
    pub fn floating(&self) -> bool {
        self.floating
    }

    /// The tip link of the kinematics studied.
    pub fn tip(&self) -> &str {
        &self.tip
    }
}

/// The 2-norm condition number of the symmetric `n × n` matrix `m` (row-major).
fn condition(m: &[f64], n: usize) -> f64 {
    let eig = DMatrix::from_row_slice(n, n, m).symmetric_eigenvalues();
    let (lo, hi) = eig.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &e| {
        (lo.min(e.abs()), hi.max(e.abs()))
    });
    hi / lo
}

/// The maximum and the 99th percentile of some errors.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Spread {
    /// The largest.
    pub max: f64,
    /// The 99th percentile (nearest rank).
    pub p99: f64,
    /// The median.
    pub median: f64,
    /// How many.
    pub count: usize,
}

impl Spread {
    /// The spread of `errors` (NaN sorts last, so it shows as the maximum).
    pub fn of(errors: impl IntoIterator<Item = f64>) -> Spread {
        let mut e: Vec<f64> = errors.into_iter().collect();
        if e.is_empty() {
            return Spread::default();
        }
        e.sort_by(|a, b| a.total_cmp(b));
        let rank = |p: f64| e[(((p * e.len() as f64).ceil() as usize).max(1) - 1).min(e.len() - 1)];
        Spread {
            max: *e.last().expect("not empty"),
            p99: rank(0.99),
            median: rank(0.5),
            count: e.len(),
        }
    }
}

/// The study's summary of one robot.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Summary {
    /// Tip position, metres.
    pub fk_position: Spread,
    /// Tip rotation, radians.
    pub fk_rotation: Spread,
    /// Jacobian, relative.
    pub jacobian: Spread,
    /// Mass matrix, relative.
    pub mass_matrix: Spread,
    /// Gravity, relative (count 0 where `g` vanishes identically).
    pub gravity: Spread,
    /// Inverse dynamics, relative.
    pub inverse_dynamics: Spread,
    /// Forward dynamics, relative.
    pub forward_dynamics: Spread,
    /// Forward dynamics' error by decade of `cond(M)`: `(decade, spread,
    /// spread of error / (cond(M) · 2⁻²⁴))`, decade `d` holding
    /// `10^d ≤ cond(M) < 10^(d+1)`.
    pub forward_dynamics_by_condition: Vec<(i32, Spread, Spread)>,
    /// The largest `cond(M)` met.
    pub max_condition: f64,
}

impl Summary {
    /// The summary of `errors`.
    pub fn of(errors: &[StateErrors]) -> Summary {
        let spread = |f: fn(&StateErrors) -> f64| Spread::of(errors.iter().map(f));
        let mut decades: Vec<i32> = errors
            .iter()
            .map(|e| e.cond_mass_matrix.log10().floor() as i32)
            .collect();
        decades.sort_unstable();
        decades.dedup();
        let u = f32::EPSILON as f64 / 2.0;
        let by_condition = decades
            .into_iter()
            .map(|d| {
                let in_decade = || {
                    errors
                        .iter()
                        .filter(move |e| e.cond_mass_matrix.log10().floor() as i32 == d)
                };
                (
                    d,
                    Spread::of(in_decade().map(|e| e.forward_dynamics)),
                    Spread::of(in_decade().map(|e| e.forward_dynamics / (e.cond_mass_matrix * u))),
                )
            })
            .collect();
        Summary {
            fk_position: spread(|e| e.fk_position),
            fk_rotation: spread(|e| e.fk_rotation),
            jacobian: spread(|e| e.jacobian),
            mass_matrix: spread(|e| e.mass_matrix),
            gravity: Spread::of(errors.iter().filter_map(|e| e.gravity)),
            inverse_dynamics: spread(|e| e.inverse_dynamics),
            forward_dynamics: spread(|e| e.forward_dynamics),
            forward_dynamics_by_condition: by_condition,
            max_condition: errors
                .iter()
                .map(|e| e.cond_mass_matrix)
                .fold(0.0, f64::max),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_ranks() {
        let s = Spread::of((1..=200).map(|k| k as f64));
        assert_eq!(
            (s.max, s.p99, s.median, s.count),
            (200.0, 198.0, 100.0, 200)
        );
    }

    #[test]
    fn states_are_reproducible_and_in_f32() {
        let urdf = r#"<robot name="two">
          <link name="base"/>
          <link name="a"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
          <link name="b"><inertial><origin xyz="0.5 0 0"/><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
          <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
          <joint name="j2" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0.5 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
        </robot>"#;
        let model = Model::from_urdf_str(urdf, "two.urdf").unwrap();
        let study = Study::new(&model, None).unwrap();
        assert_eq!(study.tip(), "b");
        let (q, v, _, _) = study.state(7, 3);
        assert_eq!(study.state(7, 3).0, q);
        assert!(q[0].abs() <= 1.0 && q[1].abs() <= 3.0);
        assert!(q.iter().chain(&v).all(|&x| x == x as f32 as f64));
        let e = study.errors(7, 3);
        // Single precision: errors of order 1e-7, not zero and not large.
        assert!(e.mass_matrix > 0.0 && e.mass_matrix < 1e-5, "{e:?}");
        assert!(e.fk_position < 1e-6, "{e:?}");
    }
}
