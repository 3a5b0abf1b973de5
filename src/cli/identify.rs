//! `symdyn identify`: estimate a robot's base inertial parameters.
//!
//! Without `--data` it runs the whole experiment in simulation: an exciting
//! Fourier trajectory within the joint limits ([`identify::excitation`]),
//! torques of a "true" robot that differs from the URDF (masses perturbed, a
//! payload on the last body) plus Gaussian noise, weighted least squares,
//! and the errors of the estimate and of its torque predictions on a fresh
//! trajectory, against the URDF model's. With `--data FILE` it fits a
//! recording of `q, qd, qdd, tau` instead ([`data`]) and validates on its
//! last `--validate` fraction.

use std::path::PathBuf;

use clap::Args;
use nalgebra::{DVector, Matrix3, Vector3};
use symdyn::runtime::Model;
use symdyn::runtime::identify::{
    self, BaseParams, Estimate, ExcitationSpec, FourierTrajectory, Sample, add_noise,
    least_squares, measure, model_params, param_name, perturbed_masses, prediction_rms, stack_base,
    torque_rms, with_payload,
};

use super::{CliError, load_model};

mod data;

#[derive(Args, Debug)]
pub struct IdentifyArgs {
    /// A bundled robot (ur5e, panda, planar2r, awkward, hobby5).
    #[arg(long, conflicts_with = "urdf")]
    robot: Option<String>,
    /// A URDF file instead.
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// A recording to identify from: a CSV with a header naming the columns
    /// q1..qN, qd1..qdN, qdd1..qdN, tau1..tauN (joints in model order, any
    /// column order, other columns ignored). Without it, a simulated experiment.
    #[arg(long)]
    data: Option<PathBuf>,
    /// Fraction of the recording (its last rows) held out to validate the
    /// torque predictions (--data only; 0: validate in-sample).
    #[arg(long, default_value_t = 0.25, requires = "data")]
    validate: f64,
    /// Seed of the excitation draws, the true robot and the noise.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Torque noise: σ_j is this fraction of joint j's RMS torque.
    #[arg(long, default_value_t = 0.01, conflicts_with = "data")]
    noise: f64,
    /// Period of the Fourier series, s.
    #[arg(long, default_value_t = 10.0, conflicts_with = "data")]
    period: f64,
    /// Length of the recording, s (default: one period).
    #[arg(long, conflicts_with = "data")]
    duration: Option<f64>,
    /// Sample rate of the recording, Hz.
    #[arg(long, default_value_t = 100.0, conflicts_with = "data")]
    rate: f64,
    /// Harmonics of the Fourier series.
    #[arg(long, default_value_t = 5, conflicts_with = "data")]
    harmonics: usize,
    /// Random draws of the Fourier coefficients; the best by condition number is kept.
    #[arg(long, default_value_t = 16, conflicts_with = "data")]
    draws: usize,
    /// Acceleration bound of every joint, rad/s² (m/s² for prismatic joints).
    #[arg(long, default_value_t = 5.0, conflicts_with = "data")]
    acceleration_limit: f64,
    /// The true robot's bodies are this much heavier or lighter (each body's
    /// parameters times 1 + u, u uniform in [−spread, spread]).
    #[arg(long, default_value_t = 0.2, conflicts_with = "data")]
    mass_spread: f64,
    /// Payload of the true robot on its last body, kg.
    #[arg(long, default_value_t = 1.0, conflicts_with = "data")]
    payload: f64,
    /// The payload's centre of mass in the last body's frame, m.
    #[arg(long, num_args = 3, value_names = ["X", "Y", "Z"], allow_negative_numbers = true,
          default_values_t = [0.0, 0.0, 0.05], conflicts_with = "data")]
    payload_com: Vec<f64>,
    /// Gravity in the base frame, m/s².
    #[arg(long, num_args = 3, value_names = ["X", "Y", "Z"], allow_negative_numbers = true,
          default_values_t = [0.0, 0.0, -9.81])]
    gravity: Vec<f64>,
    /// Directory for estimates.csv (and, in simulation, measurements.csv,
    /// the noisy recording in the format --data reads).
    #[arg(long)]
    out: Option<PathBuf>,
}

fn positive(name: &str, x: f64, allow_zero: bool) -> Result<(), CliError> {
    if x.is_finite() && (x > 0.0 || (allow_zero && x == 0.0)) {
        Ok(())
    } else {
        let what = if allow_zero {
            "non-negative"
        } else {
            "positive"
        };
        Err(format!("--{name} must be finite and {what}, got {x}").into())
    }
}

pub fn run(a: IdentifyArgs) -> Result<(), CliError> {
    let model = load_model(a.robot.as_deref(), a.urdf.as_deref())?;
    if a.gravity.iter().any(|g| !g.is_finite()) {
        return Err("--gravity must be finite".into());
    }
    let gravity = Vector3::new(a.gravity[0], a.gravity[1], a.gravity[2]);
    let base = identify::base_params(&model, &gravity)?;
    if let Some(dir) = &a.out {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    match &a.data {
        Some(path) => recorded(&a, &model, &gravity, &base, path),
        None => simulated(&a, &model, &gravity, &base),
    }
}

/// The samples of one period or `duration` at `rate`.
fn times(duration: f64, rate: f64) -> Vec<f64> {
    let n = (duration * rate).round().max(1.0) as usize;
    (0..n).map(|k| k as f64 / rate).collect()
}

fn simulated(
    a: &IdentifyArgs,
    model: &Model,
    gravity: &Vector3<f64>,
    base: &BaseParams,
) -> Result<(), CliError> {
    positive("noise", a.noise, true)?;
    positive("period", a.period, false)?;
    positive("rate", a.rate, false)?;
    positive("acceleration-limit", a.acceleration_limit, false)?;
    positive("payload", a.payload, true)?;
    if !(a.mass_spread.is_finite() && (0.0..1.0).contains(&a.mass_spread)) {
        return Err(format!("--mass-spread must be in [0, 1), got {}", a.mass_spread).into());
    }
    if a.payload_com.iter().any(|x| !x.is_finite()) {
        return Err("--payload-com must be finite".into());
    }
    let duration = a.duration.unwrap_or(a.period);
    positive("duration", duration, false)?;
    for (name, n) in [("harmonics", a.harmonics), ("draws", a.draws)] {
        if n == 0 {
            return Err(format!("--{name} must be at least 1").into());
        }
    }
    let spec = ExcitationSpec {
        period: a.period,
        harmonics: a.harmonics,
        acceleration_limit: a.acceleration_limit,
        draws: a.draws,
        seed: a.seed,
        ..ExcitationSpec::default()
    };
    let nv = model.nv();
    let excitation = identify::excitation(model, gravity, base, &spec)?;
    let trajectory = &excitation.trajectory;

    // The true robot.
    let urdf = model_params(model);
    let (mut truth, factors) = perturbed_masses(&urdf, a.mass_spread, a.seed.wrapping_add(1));
    let com = Vector3::new(a.payload_com[0], a.payload_com[1], a.payload_com[2]);
    // A 10 cm cube of the payload's mass about its centre.
    let cube = Matrix3::identity() * (a.payload * 0.1f64.powi(2) / 6.0);
    with_payload(&mut truth, a.payload, com, cube)?;

    // Measurements along the excitation, with noise.
    let t = times(duration, a.rate);
    let mut samples = measure(model, gravity, &truth, trajectory, &t)?;
    let rms = torque_rms(&samples);
    let sigma: Vec<f64> = rms.iter().map(|r| a.noise * r).collect();
    add_noise(&mut samples, &sigma, a.seed.wrapping_add(2));
    let (yb, tau) = stack_base(model, gravity, base, &samples)?;
    // With no noise there is nothing to weight by: unweighted.
    let weights = sigma.iter().all(|s| *s > 0.0).then_some(sigma.as_slice());
    let est = least_squares(&yb, &tau, nv, weights)?;

    // Validation on a fresh trajectory (another draw, fresh noise).
    let mut rng = symdyn::runtime::ik::SplitMix64::new(a.seed.wrapping_add(3));
    let fresh = spec.draw(model, &mut rng)?;
    let clean = measure(model, gravity, &truth, &fresh, &times(a.period, a.rate))?;
    let mut noisy = clean.clone();
    add_noise(&mut noisy, &sigma, a.seed.wrapping_add(4));
    let (yv, tau_v) = stack_base(model, gravity, base, &noisy)?;
    let (_, tau_clean) = stack_base(model, gravity, base, &clean)?;

    let beta_true = DVector::from_vec(base.of(&truth));
    let beta_urdf = DVector::from_vec(base.of(&urdf));
    let rel = |b: &DVector<f64>| (b - &beta_true).norm() / beta_true.norm();
    let z_max = (0..base.count())
        .map(|k| (est.beta[k] - beta_true[k]).abs() / est.std_dev[k])
        .fold(0.0f64, f64::max);

    let mut o = String::new();
    header(&mut o, model, base);
    let lim = limits_used(model, &spec, trajectory);
    o += &format!(
        "excitation: Fourier series, {} harmonics, period {} s, best of {} draws by condition number\n",
        a.harmonics, a.period, a.draws
    );
    o += &format!(
        "  condition number of the stacked base regressor   {:.3e}  (worst draw {:.3e})\n",
        excitation.condition, excitation.worst_condition
    );
    o += &format!(
        "  peak use of the limits: position {:.0} %, velocity {:.0} %, acceleration {:.0} % (of {} rad/s²)\n",
        100.0 * lim.0,
        100.0 * lim.1,
        100.0 * lim.2,
        a.acceleration_limit
    );
    o += &format!(
        "true robot: body masses × [{}], payload {} kg at ({}, {}, {}) m in the last body's frame ({})\n",
        factors
            .iter()
            .map(|f| format!("{f:.3}"))
            .collect::<Vec<_>>()
            .join(", "),
        a.payload,
        com[0],
        com[1],
        com[2],
        model.joints.last().map_or("", |j| j.child_link.as_str())
    );
    o += &format!(
        "measurements: {} samples at {} Hz ({} s), noise σ_j = {} % of joint j's RMS torque\n",
        samples.len(),
        a.rate,
        duration,
        100.0 * a.noise
    );
    o += &format!(
        "estimate: {} least squares, condition number {:.3e}\n\n",
        if weights.is_some() {
            "weighted (1/σ_j²)"
        } else {
            "unweighted"
        },
        est.condition
    );
    o += &format!(
        "  {:<44}{:>14}{:>14}\n",
        "base parameters", "URDF model", "identified"
    );
    o += &format!(
        "  {:<44}{:>14.3e}{:>14.3e}\n",
        "|β − β_true| / |β_true|",
        rel(&beta_urdf),
        rel(&est.beta)
    );
    o += &format!(
        "  {:<44}{:>14}{:>14.2}\n\n",
        "max |β̂_k − β_true,k| / σ(β̂_k)", "", z_max
    );
    let units = units(model);
    let rows: Vec<(&str, Vec<f64>)> = vec![
        ("noise σ", sigma.clone()),
        ("URDF model", prediction_rms(&yv, &tau_v, nv, &beta_urdf)),
        (
            "identified model",
            prediction_rms(&yv, &tau_v, nv, &est.beta),
        ),
        (
            "identified − noise-free truth",
            prediction_rms(&yv, &tau_clean, nv, &est.beta),
        ),
    ];
    joint_table(
        &mut o,
        &format!("torque prediction RMS on a fresh trajectory, {units}"),
        nv,
        &rows,
    );
    o += "\n";
    parameter_table(&mut o, base, &beta_urdf, &est, Some(&beta_true));
    if let Some(dir) = &a.out {
        let rows = estimate_rows(base, &beta_urdf, &est, Some(&beta_true));
        data::write_estimates(&dir.join("estimates.csv"), &rows)?;
        data::write_samples(&dir.join("measurements.csv"), &t, &samples, model.nq(), nv)?;
        o += &format!(
            "\nwrote {} and {}\n",
            dir.join("estimates.csv").display(),
            dir.join("measurements.csv").display()
        );
    }
    print!("{o}");
    Ok(())
}

fn recorded(
    a: &IdentifyArgs,
    model: &Model,
    gravity: &Vector3<f64>,
    base: &BaseParams,
    path: &std::path::Path,
) -> Result<(), CliError> {
    if !(a.validate.is_finite() && (0.0..1.0).contains(&a.validate)) {
        return Err(format!("--validate must be in [0, 1), got {}", a.validate).into());
    }
    let nv = model.nv();
    let samples: Vec<Sample> = data::read(path, model.nq(), nv)?;
    let held = (samples.len() as f64 * a.validate).round() as usize;
    let (fit, check) = if held == 0 {
        (&samples[..], &samples[..])
    } else {
        samples.split_at(samples.len() - held)
    };
    let file = path.display();
    let (yb, tau) = stack_base(model, gravity, base, fit)?;
    let est = least_squares(&yb, &tau, nv, None).map_err(|e| format!("{file}: {e}"))?;
    let (yv, tau_v) = stack_base(model, gravity, base, check)?;
    let beta_urdf = DVector::from_vec(base.of(&model_params(model)));

    let mut o = String::new();
    header(&mut o, model, base);
    o += &format!(
        "data: {file}, {} samples; estimate on the first {}, validate on {}\n",
        samples.len(),
        fit.len(),
        if held == 0 {
            "the same samples (in-sample, --validate 0)".to_string()
        } else {
            format!("the last {held}")
        }
    );
    o += &format!(
        "estimate: weighted least squares, σ_j from the residuals of each joint's own fit; condition number {:.3e}\n\n",
        est.condition
    );
    let units = units(model);
    let rows: Vec<(&str, Vec<f64>)> = vec![
        ("noise σ (estimated)", est.sigma.clone()),
        ("URDF model", prediction_rms(&yv, &tau_v, nv, &beta_urdf)),
        (
            "identified model",
            prediction_rms(&yv, &tau_v, nv, &est.beta),
        ),
    ];
    joint_table(
        &mut o,
        &format!("torque prediction RMS on the validation samples, {units}"),
        nv,
        &rows,
    );
    o += "\n";
    parameter_table(&mut o, base, &beta_urdf, &est, None);
    if let Some(dir) = &a.out {
        let rows = estimate_rows(base, &beta_urdf, &est, None);
        data::write_estimates(&dir.join("estimates.csv"), &rows)?;
        o += &format!("\nwrote {}\n", dir.join("estimates.csv").display());
    }
    print!("{o}");
    Ok(())
}

fn header(o: &mut String, model: &Model, base: &BaseParams) {
    *o += &format!(
        "identify {}: {} joints, {} bodies, {} inertial parameters, {} base parameters\n",
        model.name,
        model.nv(),
        model.bodies(),
        10 * model.bodies(),
        base.count()
    );
}

fn units(model: &Model) -> &'static str {
    if model.joints.iter().all(|j| j.kind.is_rotational()) {
        "N·m"
    } else {
        "N·m or N"
    }
}

/// The largest fraction of each limit the trajectory's guaranteed bounds
/// use: `(position deviation, velocity, acceleration)`.
fn limits_used(model: &Model, spec: &ExcitationSpec, t: &FourierTrajectory) -> (f64, f64, f64) {
    let mut used = (0.0f64, 0.0f64, 0.0f64);
    for (i, (_, dev, vel)) in spec.joint_limits(model).into_iter().enumerate() {
        let (p, v, acc) = t.bounds(i);
        used.0 = used.0.max(p / (dev / spec.range_fraction));
        used.1 = used.1.max(v / vel);
        used.2 = used.2.max(acc / spec.acceleration_limit);
    }
    used
}

fn joint_table(o: &mut String, title: &str, nv: usize, rows: &[(&str, Vec<f64>)]) {
    *o += &format!("  {title}\n");
    *o += &format!("  {:<32}", "joint");
    for j in 1..=nv {
        *o += &format!("{:>10}", format!("j{j}"));
    }
    *o += "\n";
    for (name, values) in rows {
        *o += &format!("  {name:<32}");
        for v in values {
            // Four decimals, or four significant digits for small values.
            let cell = if *v == 0.0 || v.abs() >= 0.01 {
                format!("{v:.4}")
            } else {
                format!("{v:.3e}")
            };
            *o += &format!("{cell:>10}");
        }
        *o += "\n";
    }
}

fn parameter_table(
    o: &mut String,
    base: &BaseParams,
    urdf: &DVector<f64>,
    est: &Estimate,
    truth: Option<&DVector<f64>>,
) {
    *o += &format!(
        "  {:>3}  {:<40}{:>12}{:>12}{:>11}",
        "#", "base parameter (its column)", "URDF", "identified", "σ"
    );
    if truth.is_some() {
        *o += &format!("{:>12}{:>10}", "true", "error/σ");
    }
    *o += "\n";
    for (k, name) in base.names.iter().enumerate() {
        // The standard parameter whose column it is, and how many others it
        // combines (estimates.csv has the whole combination).
        let others = base.map[k].iter().filter(|&&v| v != 0.0).count() - 1;
        let name = match others {
            0 => name.clone(),
            1 => format!("{} (+ 1 term)", param_name(base.columns[k])),
            n => format!("{} (+ {n} terms)", param_name(base.columns[k])),
        };
        *o += &format!(
            "  {k:>3}  {name:<40}{:>12.4e}{:>12.4e}{:>11.2e}",
            urdf[k], est.beta[k], est.std_dev[k]
        );
        if let Some(t) = truth {
            *o += &format!(
                "{:>12.4e}{:>10.2}",
                t[k],
                (est.beta[k] - t[k]) / est.std_dev[k]
            );
        }
        *o += "\n";
    }
}

fn estimate_rows<'a>(
    base: &'a BaseParams,
    urdf: &DVector<f64>,
    est: &Estimate,
    truth: Option<&DVector<f64>>,
) -> Vec<data::EstimateRow<'a>> {
    base.names
        .iter()
        .enumerate()
        .map(|(k, name)| data::EstimateRow {
            name,
            urdf: urdf[k],
            estimate: est.beta[k],
            std_dev: est.std_dev[k],
            truth: truth.map(|t| t[k]),
        })
        .collect()
}
