//! The cost of a control tick and of a simulation step on the generated UR5e,
//! and of the same tick on the generic runtime model (criterion).
//!
//! `cargo bench -p symdyn-benches --bench control`. A tick allocates nothing (asserted by the
//! counting-allocator test in `runtime/tests/control_sim.rs`); this measures
//! its time.

use std::hint::black_box;
use std::time::Duration;

use criterion::Criterion;
use symdyn::generated::Ur5e;
use symdyn::runtime::control::{
    ComputedTorque, Controller, Gains, JointTarget, PdGravity, Pid, PidGains,
};
use symdyn::runtime::simulate::{Integrator, SimConfig, Simulator, State};
use symdyn::runtime::{Dynamics, GenericRobot, JointVector, Model};

fn main() {
    let mut c = Criterion::default()
        .sample_size(60)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .configure_from_args();
    let hold = JointVector::<6>::from([0.0, -1.0, 1.2, -0.5, 1.2, 0.0]);
    let q = hold + JointVector::from([0.1, -0.1, 0.1, 0.1, -0.1, 0.1]);
    let qd = JointVector::<6>::from([0.1, -0.2, 0.3, 0.0, 0.1, -0.1]);
    let target = JointTarget::hold(hold);
    let gains = Gains::for_pose(&Ur5e, &hold, 30.0, 1.0);
    let rated = JointVector::from([150.0, 150.0, 150.0, 28.0, 28.0, 28.0]);
    let pid_gains =
        PidGains::from_mass_matrix(&Ur5e.mass_matrix(&hold), 30.0, 1.0, 0.25, rated * 0.5);
    let model = Model::from_urdf_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../generated/robots/ur5e.urdf"
    ))
    .unwrap();
    let generic = GenericRobot::<6>::new(model, None).unwrap();

    let mut group = c.benchmark_group("control/ur5e");
    let mut tick = |name: &str, ctl: &mut dyn Controller<6>| {
        let mut k = 0u64;
        group.bench_function(name, |b| {
            b.iter(|| {
                k += 1;
                black_box(ctl.torque(black_box(k as f64 * 1e-3), black_box(&q), black_box(&qd)))
            })
        });
    };
    tick(
        "pd_gravity_tick/generated",
        &mut PdGravity::new(&Ur5e, target, gains),
    );
    tick(
        "pd_gravity_tick/generic",
        &mut PdGravity::new(&generic, target, gains),
    );
    tick(
        "pid_tick/generated",
        &mut Pid::new(&Ur5e, target, pid_gains),
    );
    tick(
        "computed_torque_tick/generated",
        &mut ComputedTorque::new(&Ur5e, target, Gains::from_natural_frequency(20.0, 1.0)),
    );
    tick(
        "computed_torque_tick/generic",
        &mut ComputedTorque::new(&generic, target, Gains::from_natural_frequency(20.0, 1.0)),
    );
    group.finish();

    let mut group = c.benchmark_group("simulate/ur5e");
    let tau = JointVector::<6>::zeros();
    for (name, integrator) in [
        ("rk4_step", Integrator::Rk4),
        ("semi_implicit_euler_step", Integrator::SemiImplicitEuler),
    ] {
        let config = SimConfig {
            integrator,
            ..SimConfig::default()
        };
        let sim = Simulator::new(&Ur5e, config).unwrap();
        group.bench_function(format!("{name}/generated"), |b| {
            b.iter(|| {
                let mut s = State { t: 0.0, q, qd };
                sim.step(black_box(&mut s), black_box(&tau)).unwrap();
                black_box(s)
            })
        });
        let sim = Simulator::new(&generic, config).unwrap();
        group.bench_function(format!("{name}/generic"), |b| {
            b.iter(|| {
                let mut s = State { t: 0.0, q, qd };
                sim.step(black_box(&mut s), black_box(&tau)).unwrap();
                black_box(s)
            })
        });
    }
    group.finish();
    c.final_summary();
}
