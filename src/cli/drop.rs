//! `symdyn drop`: the bundled quadruped (Unitree A1 on a floating base) falls
//! freely from a height, tumbling and flailing its legs, with no torques and
//! no contacts. Physics says:
//! - the linear momentum changes by exactly `m g t`;
//! - the angular momentum about the centre of mass stays constant;
//! - the energy `T + U` stays constant.
//!
//! The run integrates the generated forward dynamics with RKMK4 on the
//! manifold (`free_flyer::rkmk4_step`), measures the three against their
//! predictions (momentum from the generated centroidal momentum matrix,
//! `h_G = A_G v`), prints the deviations, writes `drop.csv` and plots them
//! against time (`drop_linear`, `drop_angular`, `drop_energy`, each `.png`
//! and `.svg`).
//! Deviations beyond the integrator's error (1e-6 relative) fail the run.

use std::io::Write as _;
use std::path::PathBuf;

use clap::Args;
use nalgebra::SVector;
use symdyn::generated::quadruped;
use symdyn::runtime::free_flyer::{quaternion_norm_error, rkmk4_step};

use super::CliError;
use super::args::{check_positive, create_out_dir, num, sample_count};
use super::plot::{LinePlot, PALETTE, Series};

const NQ: usize = quadruped::NQ;
const NV: usize = quadruped::NV;

/// Relative deviation from the physics above which the run fails: RKMK4's
/// error at the default step is ~1e-12; 1e-6 leaves room for coarse steps
/// while catching any wrong term of the dynamics (those show at 1e-2).
const TOLERANCE: f64 = 1e-6;

#[derive(Args, Debug)]
pub struct DropArgs {
    /// Initial height of the trunk, m (there is no ground: the robot falls
    /// 4.9 m in the first second).
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    height: f64,
    /// Initial tumble: the trunk's angular velocity, rad/s, about the body
    /// axis (1, 2, 3)/√14 (the legs start with alternating rates of the same size).
    #[arg(long, default_value_t = 3.0, allow_negative_numbers = true)]
    spin: f64,
    /// Simulated time, s.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    duration: f64,
    /// Integration step, s.
    #[arg(long, default_value_t = 1e-3, allow_negative_numbers = true)]
    dt: f64,
    /// Output directory for drop.csv and the plots.
    #[arg(long, default_value = "drop")]
    out: PathBuf,
}

/// One recorded sample.
struct Sample {
    t: f64,
    /// Linear momentum, world axes, kg m/s.
    p: [f64; 3],
    /// Angular momentum about the CoM, world axes, kg m²/s.
    k: [f64; 3],
    energy: f64,
    com_z: f64,
    /// The trunk's angular velocity, trunk frame, rad/s.
    omega: [f64; 3],
}

fn sample(t: f64, q: &[f64; NQ], v: &[f64; NV]) -> Sample {
    let ag = quadruped::centroidal_momentum_matrix(q);
    let h: [f64; 6] = std::array::from_fn(|r| (0..NV).map(|c| ag[r][c] * v[c]).sum());
    // The CoM height from the potential energy: U = −m g·c with g = (0, 0, −g_z).
    let u = quadruped::potential_energy(q);
    let com_z = u / (quadruped::TOTAL_MASS * -quadruped::GRAVITY[2]);
    Sample {
        t,
        p: [h[0], h[1], h[2]],
        k: [h[3], h[4], h[5]],
        energy: quadruped::kinetic_energy(q, v) + u,
        com_z,
        omega: [v[3], v[4], v[5]],
    }
}

pub fn run(a: DropArgs) -> Result<(), CliError> {
    check_positive("dt", a.dt, false)?;
    check_positive("duration", a.duration, false)?;
    for (name, x) in [("height", a.height), ("spin", a.spin)] {
        if !x.is_finite() {
            return Err(format!("--{name} must be finite, got {x}").into());
        }
    }
    let steps = sample_count(
        a.duration,
        a.dt,
        &format!("--duration {} s", num(a.duration)),
        "--duration",
    )? - 1;
    if steps == 0 {
        return Err(format!(
            "--duration {} s is less than one --dt {} s step",
            num(a.duration),
            num(a.dt)
        )
        .into());
    }
    create_out_dir(&a.out, "drop.csv and the plots")?;

    // Start: trunk at the height, tilted 0.3 rad about x, legs folded.
    let mut q = SVector::<f64, NQ>::zeros();
    q[2] = a.height;
    let half = 0.15f64;
    q[3] = half.sin();
    q[6] = half.cos();
    for leg in 0..4 {
        q[7 + 3 * leg] = 0.0;
        q[8 + 3 * leg] = 0.8;
        q[9 + 3 * leg] = -1.6;
    }
    let mut v = SVector::<f64, NV>::zeros();
    let axis = [1.0, 2.0, 3.0].map(|x: f64| x / 14f64.sqrt());
    for k in 0..3 {
        v[3 + k] = a.spin * axis[k];
    }
    v[0] = 0.5; // drifting forward
    for j in 6..NV {
        v[j] = if j % 2 == 0 { a.spin } else { -a.spin };
    }
    let zero = [0.0; NV];
    let accel = |q: &SVector<f64, NQ>, v: &SVector<f64, NV>| {
        SVector::from(quadruped::forward_dynamics(
            &(*q).into(),
            &(*v).into(),
            &zero,
        ))
    };

    let mut samples = Vec::with_capacity(steps + 1);
    samples.push(sample(0.0, &q.into(), &v.into()));
    let mut worst_quat: f64 = 0.0;
    for s in 1..=steps {
        (q, v) = rkmk4_step(&q, &v, a.dt, accel);
        if !(q.iter().all(|x| x.is_finite()) && v.iter().all(|x| x.is_finite())) {
            return Err(format!(
                "the simulation diverged at t = {} s; take a smaller --dt",
                num(s as f64 * a.dt)
            )
            .into());
        }
        worst_quat = worst_quat.max(quaternion_norm_error(&q).abs());
        samples.push(sample(s as f64 * a.dt, &q.into(), &v.into()));
    }

    // Against the predictions.
    let m = quadruped::TOTAL_MASS;
    let g = quadruped::GRAVITY;
    let first = &samples[0];
    let t_end = samples.last().map_or(0.0, |s| s.t);
    let p_scale = (0..3)
        .map(|i| first.p[i].abs())
        .fold(m * g[2].abs() * t_end, f64::max);
    let k_scale = first.k.iter().map(|x| x * x).sum::<f64>().sqrt();
    let e_scale = first
        .energy
        .abs()
        .max(m * g[2].abs() * a.height.abs())
        .max(1e-300);
    let (mut dp, mut dk, mut de): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for s in &samples {
        for (i, gi) in g.iter().enumerate() {
            dp = dp.max((s.p[i] - first.p[i] - m * gi * s.t).abs());
            dk = dk.max((s.k[i] - first.k[i]).abs());
        }
        de = de.max((s.energy - first.energy).abs());
    }
    let last = samples.last().expect("at least two samples");
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "drop: quadruped (Unitree A1, {m:.3} kg, {} joints) in free fall for {} s, dt {} s, RKMK4, generated dynamics",
        quadruped::JOINTS,
        num(t_end),
        num(a.dt)
    )?;
    writeln!(
        out,
        "  CoM height {:.4} m -> {:.4} m (free fall predicts {:.4} m)",
        first.com_z,
        last.com_z,
        first.com_z + first.p[2] / m * t_end + 0.5 * g[2] * t_end * t_end
    )?;
    writeln!(
        out,
        "  quantity                          predicted          max deviation   relative"
    )?;
    let rows = [
        ("linear momentum p(t) - p(0)", "m g t", dp, dp / p_scale),
        (
            "angular momentum about the CoM",
            "constant",
            dk,
            dk / k_scale.max(1e-300),
        ),
        ("energy T + U", "constant (drift)", de, de / e_scale),
    ];
    let mut failed = Vec::new();
    for (name, predicted, abs, rel) in rows {
        let verdict = if rel <= TOLERANCE { "ok" } else { "FAILED" };
        writeln!(
            out,
            "  {name:<32}  {predicted:<17}  {abs:>13.3e}  {rel:>9.2e}  {verdict}"
        )?;
        if rel > TOLERANCE {
            failed.push(name);
        }
    }
    writeln!(
        out,
        "  |quaternion| - 1 at most {worst_quat:.1e} (not re-normalised)"
    )?;

    // CSV and plots.
    let csv_path = a.out.join("drop.csv");
    let mut w = csv::Writer::from_path(&csv_path)
        .map_err(|e| format!("{}: cannot write: {e}", csv_path.display()))?;
    w.write_record([
        "t",
        "px",
        "py",
        "pz",
        "pz_predicted",
        "kx",
        "ky",
        "kz",
        "energy",
        "com_z",
    ])?;
    for s in &samples {
        let row = [
            s.t,
            s.p[0],
            s.p[1],
            s.p[2],
            first.p[2] + m * g[2] * s.t,
            s.k[0],
            s.k[1],
            s.k[2],
            s.energy,
            s.com_z,
        ];
        w.write_record(row.iter().map(|x| format!("{x:.12e}")))?;
    }
    w.flush()?;
    let series = |f: &dyn Fn(&Sample) -> f64| -> Vec<(f64, f64)> {
        samples.iter().map(|s| (s.t, f(s))).collect()
    };
    let mut linear = LinePlot::new(
        "Free fall: linear momentum (solid) and p(0) + m g t (dashed)",
        "t [s]",
        "p [kg m/s]",
    );
    let mut angular = LinePlot::new(
        "Free fall: angular momentum about the CoM (constant) and the trunk's rates (tumbling)",
        "t [s]",
        "k_G [kg m^2/s], omega [rad/s]",
    );
    for i in 0..3 {
        let axis = ["x", "y", "z"][i];
        linear.series.push(Series::new(
            format!("p_{axis}"),
            series(&|s| s.p[i]),
            PALETTE[i],
        ));
        linear.series.push(
            Series::new(
                format!("p_{axis}(0) + m g_{axis} t"),
                series(&|s| first.p[i] + m * g[i] * s.t),
                PALETTE[7],
            )
            .dashed()
            .width(1),
        );
        angular.series.push(Series::new(
            format!("k_G,{axis}"),
            series(&|s| s.k[i]),
            PALETTE[i],
        ));
        angular.series.push(
            Series::new(
                format!("trunk omega_{axis} (body)"),
                series(&|s| s.omega[i]),
                PALETTE[3 + i],
            )
            .dashed()
            .width(1),
        );
    }
    let linear_files = linear.write(&a.out.join("drop_linear"))?;
    let angular_files = angular.write(&a.out.join("drop_angular"))?;
    let mut energy = LinePlot::new(
        "Free fall: energy drift E(t) - E(0)",
        "t [s]",
        "E - E(0) [J]",
    );
    energy.series.push(Series::new(
        "E(t) - E(0)",
        series(&|s| s.energy - first.energy),
        PALETTE[0],
    ));
    energy.legend_room = false;
    let energy_files = energy.write(&a.out.join("drop_energy"))?;
    writeln!(
        out,
        "wrote {}, {}, {}, {} (and .svg)",
        csv_path.display(),
        linear_files[0].display(),
        angular_files[0].display(),
        energy_files[0].display()
    )?;
    if failed.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{} deviate from the physics by more than {TOLERANCE:e} relative",
            failed.join(", ")
        )
        .into())
    }
}
