//! The runtime's iLQR over the generated UR5e's exact step Jacobians: a
//! torque-limited point-to-point move. The cost falls at every iteration
//! (the line search accepts only improvements), the move ends at the goal at
//! rest, the torques respect the limits, and replaying the torques in the
//! simulator reproduces the trajectory bit for bit.

use symdyn::generated::Ur5e;
use symdyn::runtime::JointVector;
use symdyn::runtime::ilqr::{Ilqr, IlqrProblem};
use symdyn::runtime::simulate::{Integrator, SimConfig, Simulator, State};

#[test]
fn torque_limited_point_to_point_on_the_generated_ur5e() {
    let config = SimConfig {
        dt: 0.01,
        integrator: Integrator::Rk4,
        ..SimConfig::default()
    };
    let sim = Simulator::new(&Ur5e, config).unwrap();
    let start = JointVector::<6>::from([0.0, -1.2, 1.0, -1.4, -1.57, 0.0]);
    let goal = JointVector::<6>::from([1.2, -0.6, 0.3, -1.0, -1.2, 0.8]);
    // Below the unlimited solution's peaks (26, 63, 29 N·m on the first three
    // joints) and above the goal's gravity torque (53 N·m on the shoulder).
    let limit = JointVector::<6>::from([20.0, 60.0, 25.0, 14.0, 14.0, 14.0]);
    let problem = IlqrProblem::point_to_point(&Ur5e, State::at_rest(start), goal, 100, limit);
    let mut ilqr = Ilqr::<_, 6, 12>::new(&sim, problem);
    let report = ilqr.solve(100);
    let c = &report.costs;
    assert!(c.len() > 3, "iterations: {c:?}");
    assert!(c.windows(2).all(|w| w[1] < w[0]), "the cost falls: {c:?}");
    assert!(c[c.len() - 1] < 1e-3 * c[0], "costs {c:?}");
    let end = ilqr.states().last().unwrap();
    let miss = (end.q - goal).amax();
    assert!(miss < 5e-3, "ends {miss:e} rad from the goal");
    assert!(end.qd.amax() < 5e-2, "ends at |q̇| {:e}", end.qd.amax());
    for u in ilqr.torques() {
        assert!(u.iter().zip(limit.iter()).all(|(t, l)| t.abs() <= *l));
    }
    let at_limit = |j: usize| ilqr.torques().iter().any(|u| u[j].abs() == limit[j]);
    assert!(at_limit(0) && at_limit(1), "the limits bind");
    let mut x = State::at_rest(start);
    for (u, want) in ilqr.torques().iter().zip(&ilqr.states()[1..]) {
        sim.step(&mut x, u).unwrap();
        assert_eq!((x.q, x.qd), (want.q, want.qd));
    }
}
