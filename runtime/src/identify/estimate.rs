//! Measurements and least-squares estimation of the base parameters.

use nalgebra::{DMatrix, DVector, Vector3};

use super::{FourierTrajectory, IdentifyError, regressor};
use crate::ik::SplitMix64;
use symdyn_model::Model;
use symdyn_model::params::BaseParams;

/// One measured sample: joint positions, velocities, accelerations and torques.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Positions (`nq`).
    pub q: Vec<f64>,
    /// Velocities (`nv`).
    pub qd: Vec<f64>,
    /// Accelerations (`nv`).
    pub qdd: Vec<f64>,
    /// Joint torques or forces (`nv`).
    pub tau: Vec<f64>,
}

/// A recording: samples in time order.
pub type Measurements = Vec<Sample>;

/// A standard normal number (Box–Muller on two uniforms).
pub fn gaussian(rng: &mut SplitMix64) -> f64 {
    let u1 = 1.0 - rng.next_f64(); // (0, 1]
    let u2 = rng.next_f64();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// The parameters of a "true" robot that differs from `params`: each body's
/// 10 parameters times `1 + u`, `u` uniform in `[−spread, spread]` (seeded).
/// Scaling all of a body's parameters scales its density: mass and inertia
/// change, the centre of mass stays, and the body stays physical. Returns the
/// parameters and the factors.
pub fn perturbed_masses(params: &[f64], spread: f64, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = SplitMix64::new(seed);
    let factors: Vec<f64> = (0..params.len() / 10)
        .map(|_| 1.0 + rng.uniform(-spread, spread))
        .collect();
    let out = params
        .iter()
        .enumerate()
        .map(|(k, p)| p * factors[k / 10])
        .collect();
    (out, factors)
}

/// Noise-free measurements of the robot with parameters `params` along
/// `trajectory` at `times`: `τ = Y(q, q̇, q̈) π + a ∘ q̈`, its inverse
/// dynamics (`a` the model's armature, [`armature_torque`]).
pub fn measure(
    model: &Model,
    gravity: &Vector3<f64>,
    params: &[f64],
    trajectory: &FourierTrajectory,
    times: &[f64],
) -> Result<Measurements, IdentifyError> {
    if params.len() != 10 * model.bodies() {
        return Err(IdentifyError::Length {
            what: "params",
            len: params.len(),
            expected: 10 * model.bodies(),
        });
    }
    let pi = DVector::from_column_slice(params);
    times
        .iter()
        .map(|&t| {
            let (q, qd, qdd) = trajectory.sample(t);
            let y = regressor(model, gravity, &q, &qd, &qdd)?;
            let known = armature_torque(model, &qdd);
            let tau = (y * &pi).iter().zip(&known).map(|(t, a)| t + a).collect();
            Ok(Sample { q, qd, qdd, tau })
        })
        .collect()
}

/// Root mean square of each joint's torque over `samples`.
pub fn torque_rms(samples: &[Sample]) -> Vec<f64> {
    let nv = samples.first().map_or(0, |s| s.tau.len());
    let n = samples.len().max(1) as f64;
    (0..nv)
        .map(|j| (samples.iter().map(|s| s.tau[j] * s.tau[j]).sum::<f64>() / n).sqrt())
        .collect()
}

/// Adds Gaussian noise of standard deviation `sigma[j]` to joint `j`'s torques.
pub fn add_noise(samples: &mut [Sample], sigma: &[f64], seed: u64) {
    let mut rng = SplitMix64::new(seed);
    for s in samples {
        for (t, sd) in s.tau.iter_mut().zip(sigma) {
            *t += sd * gaussian(&mut rng);
        }
    }
}

/// The base regressor and the torques stacked over `samples`: row
/// `s · nv + j` is joint `j` at sample `s`. The torques are those the
/// inertial parameters explain, `τ − a ∘ q̈`: the model's armature `a` is
/// known, not identified ([`armature_torque`]), so it is taken out first.
pub fn stack_base(
    model: &Model,
    gravity: &Vector3<f64>,
    base: &BaseParams,
    samples: &[Sample],
) -> Result<(DMatrix<f64>, DVector<f64>), IdentifyError> {
    let (nv, b) = (model.nv(), base.count());
    let mut yb = DMatrix::zeros(samples.len() * nv, b);
    let mut tau = DVector::zeros(samples.len() * nv);
    for (k, s) in samples.iter().enumerate() {
        if s.tau.len() != nv {
            return Err(IdentifyError::Length {
                what: "tau",
                len: s.tau.len(),
                expected: nv,
            });
        }
        let y = regressor(model, gravity, &s.q, &s.qd, &s.qdd)?;
        yb.view_mut((k * nv, 0), (nv, b))
            .copy_from(&y.select_columns(base.columns.iter()));
        if s.qdd.len() != nv {
            return Err(IdentifyError::Length {
                what: "qdd",
                len: s.qdd.len(),
                expected: nv,
            });
        }
        let known = armature_torque(model, &s.qdd);
        for (j, (t, a)) in s.tau.iter().zip(&known).enumerate() {
            tau[k * nv + j] = t - a;
        }
    }
    Ok((yb, tau))
}

/// The torque of the joints' armature at accelerations `qdd` (`nv`
/// entries): `a ∘ q̈` with `a` = [`Model::armature_diagonal`], the part of
/// inverse dynamics that is not linear in the inertial parameters:
/// `inverse_dynamics(q, q̇, q̈) = Y(q, q̇, q̈) π + a ∘ q̈`. Zero without armature.
///
/// # Panics
/// If `qdd.len() != model.nv()`.
pub fn armature_torque(model: &Model, qdd: &[f64]) -> Vec<f64> {
    assert_eq!(qdd.len(), model.nv(), "qdd has the model's nv entries");
    model
        .armature_diagonal()
        .iter()
        .zip(qdd)
        .map(|(a, x)| a * x)
        .collect()
}

/// A least-squares estimate of the base parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// `β̂`.
    pub beta: DVector<f64>,
    /// Covariance of `β̂`, `(Y_bᵀ W Y_b)⁻¹` with `W = diag(1/σ_j²)`.
    pub covariance: DMatrix<f64>,
    /// Standard deviations of `β̂`: the square roots of the covariance's diagonal.
    pub std_dev: DVector<f64>,
    /// The torque noise `σ_j` per joint that weighted the fit: the one
    /// given, or estimated from the residuals of an unweighted fit.
    pub sigma: Vec<f64>,
    /// Whether `sigma` was estimated from the data.
    pub sigma_estimated: bool,
    /// Condition number of the weighted stacked base regressor.
    pub condition: f64,
}

/// Weighted least squares `β̂ = argmin Σ (τ − Y_b β)_r² / σ_j(r)²` on the
/// stacked base regressor `yb` and torques `tau` (rows `s · nv + j`, as
/// [`stack_base`] makes them).
///
/// With `sigma` given (the torque noise's standard deviation per joint, all
/// positive), its weights and covariance are used as they are. With `None`,
/// the noise is estimated first (Gautier's two-step method): each joint's
/// `r_j` rows are fitted on their own by ordinary least squares, and
/// `σ_j² = ‖ρ_j‖² / (r_j − c_j)` from the residuals `ρ_j`, `c_j` the rank of
/// those rows. (The residuals of one unweighted fit of all rows would not
/// do: it spreads the noise of the joints with large torques over the
/// others.) The fit is
/// solved by SVD; a condition number above `1e12` means the data cannot tell
/// the parameters apart ([`IdentifyError::NotExciting`]).
pub fn least_squares(
    yb: &DMatrix<f64>,
    tau: &DVector<f64>,
    nv: usize,
    sigma: Option<&[f64]>,
) -> Result<Estimate, IdentifyError> {
    let (rows, b) = yb.shape();
    if tau.len() != rows {
        return Err(IdentifyError::Length {
            what: "tau",
            len: tau.len(),
            expected: rows,
        });
    }
    if nv == 0 || !rows.is_multiple_of(nv) {
        return Err(IdentifyError::InvalidValue(format!(
            "{rows} rows are not whole samples of {nv} joints"
        )));
    }
    if rows <= b {
        return Err(IdentifyError::TooFewSamples { rows, params: b });
    }
    if !yb.iter().chain(tau.iter()).all(|x| x.is_finite()) {
        return Err(IdentifyError::InvalidValue(
            "the regressor or the torques contain a non-finite number".into(),
        ));
    }
    let (sigma, estimated) = match sigma {
        Some(s) => {
            if s.len() != nv {
                return Err(IdentifyError::Length {
                    what: "sigma",
                    len: s.len(),
                    expected: nv,
                });
            }
            if !s.iter().all(|x| x.is_finite() && *x > 0.0) {
                return Err(IdentifyError::InvalidValue(format!(
                    "the noise standard deviations must be finite and positive, got {s:?}"
                )));
            }
            (s.to_vec(), false)
        }
        None => {
            let s = joint_noise(yb, tau, nv);
            (s, true)
        }
    };
    // A joint whose rows fit exactly has no noise to weight by: it gets the
    // others' scale times 1e-12; with no noise at all, the fit is unweighted
    // and its covariance zero.
    let largest = sigma.iter().fold(0.0f64, |m, x| m.max(*x));
    let weights: Vec<f64> = if largest > 0.0 {
        sigma.iter().map(|x| x.max(1e-12 * largest)).collect()
    } else {
        vec![1.0; nv]
    };
    let (beta, (condition, mut covariance)) = solve(yb, tau, &weights)?;
    if largest == 0.0 {
        covariance.fill(0.0);
    }
    let std_dev = covariance.diagonal().map(|v| v.max(0.0).sqrt());
    Ok(Estimate {
        beta,
        covariance,
        std_dev,
        sigma,
        sigma_estimated: estimated,
        condition,
    })
}

/// Each joint's noise from the residuals of its own rows' least-squares fit
/// (rank-truncated pseudo-inverse; `σ_j² = ‖ρ_j‖² / (r_j − c_j)`, 0 when
/// the rows fit exactly or are too few).
fn joint_noise(yb: &DMatrix<f64>, tau: &DVector<f64>, nv: usize) -> Vec<f64> {
    let per_joint = yb.nrows() / nv;
    (0..nv)
        .map(|j| {
            let rows: Vec<usize> = (0..per_joint).map(|k| k * nv + j).collect();
            let a = yb.select_rows(rows.iter());
            let t = tau.select_rows(rows.iter());
            let svd = a.svd(true, false);
            let s = &svd.singular_values;
            let tol = 1e-10 * s.max();
            let rank = s.iter().filter(|&&x| x > tol).count();
            let Some(u) = &svd.u else { return 0.0 };
            // ρ = t − U_r U_rᵀ t.
            let mut fitted = DVector::zeros(t.len());
            for k in (0..s.len()).filter(|&k| s[k] > tol) {
                fitted += u.column(k) * u.column(k).dot(&t);
            }
            let dof = per_joint.saturating_sub(rank);
            if dof == 0 {
                0.0
            } else {
                ((t - fitted).norm_squared() / dof as f64).sqrt()
            }
        })
        .collect()
}

/// The weighted fit: `β̂`, and the condition number and `(AᵀA)⁻¹` of the
/// weighted matrix `A` (rows divided by their joint's `σ`).
#[allow(clippy::type_complexity)]
fn solve(
    yb: &DMatrix<f64>,
    tau: &DVector<f64>,
    sigma: &[f64],
) -> Result<(DVector<f64>, (f64, DMatrix<f64>)), IdentifyError> {
    let nv = sigma.len();
    let mut a = yb.clone();
    let mut c = tau.clone();
    for r in 0..a.nrows() {
        let w = 1.0 / sigma[r % nv];
        a.row_mut(r).scale_mut(w);
        c[r] *= w;
    }
    let svd = a.svd(true, true);
    let s = &svd.singular_values;
    let (min, max) = (s.min(), s.max());
    let condition = if min > 0.0 { max / min } else { f64::INFINITY };
    if condition > 1e12 {
        return Err(IdentifyError::NotExciting { condition });
    }
    let (Some(u), Some(vt)) = (&svd.u, &svd.v_t) else {
        return Err(IdentifyError::InvalidValue(
            "SVD without its factors".into(),
        ));
    };
    // β = V Σ⁻¹ Uᵀ c, (AᵀA)⁻¹ = V Σ⁻² Vᵀ.
    let inv = s.map(|x| 1.0 / x);
    let beta = vt.transpose() * DVector::from_fn(s.len(), |k, _| inv[k] * u.column(k).dot(&c));
    let vs = vt.transpose() * DMatrix::from_diagonal(&inv);
    let covariance = &vs * vs.transpose();
    Ok((beta, (condition, covariance)))
}

/// Root mean square, per joint, of `τ − Y_b β` (rows `s · nv + j`).
pub fn prediction_rms(
    yb: &DMatrix<f64>,
    tau: &DVector<f64>,
    nv: usize,
    beta: &DVector<f64>,
) -> Vec<f64> {
    let residual = tau - yb * beta;
    let per_joint = (residual.len() / nv.max(1)).max(1);
    (0..nv)
        .map(|j| {
            let ss: f64 = (0..residual.len() / nv.max(1))
                .map(|k| residual[k * nv + j].powi(2))
                .sum();
            (ss / per_joint as f64).sqrt()
        })
        .collect()
}
