//! The generated SCARA against its closed form, and the runtime's IK,
//! controller and integrator on it, as the no_std crate uses them.
use symdyn_runtime::simulate::{SimConfig, Simulator, State};
use symdyn_runtime::{Dynamics, JointVector, Kinematics};
use symdyn_user_crate_example::forms::{ScaraFromId, ScaraKinematics, ScaraLean, ScaraNoId};
use symdyn_user_crate_example::{reach, scara, Hold, Scara};

#[test]
fn fk_and_gravity_match_closed_form() {
    for &(a, b, d, w) in &[
        (0.3, -1.1, 0.05, 0.4),
        (2.0, 0.7, 0.15, -2.0),
        (-1.4, 2.2, 0.0, 0.0),
    ] {
        let t = scara::fk(&[a, b, d, w]);
        let x = 0.35 * f64::cos(a) + 0.25 * f64::cos(a + b);
        let y = 0.35 * f64::sin(a) + 0.25 * f64::sin(a + b);
        assert!((t[0][3] - x).abs() < 1e-15 && (t[1][3] - y).abs() < 1e-15);
        assert!((t[2][3] - (0.4 - d)).abs() < 1e-15);
        // The tool's yaw is the sum of the revolute joints.
        assert!((t[1][0].atan2(t[0][0]) - (a + b + w)).abs() < 1e-12);
        // Only the quill's height changes against gravity: U = m·9.81·z with
        // ∂z/∂d = −1 (the axis points down), so g = ∂U/∂d = −(0.4 + 0.1)·9.81.
        // The tool roll's 0.1 kg rides on the quill too.
        let g = scara::gravity(&[a, b, d, w]);
        assert!(g[0].abs() < 1e-12 && g[1].abs() < 1e-12 && g[3].abs() < 1e-12);
        assert!((g[2] + 0.5 * 9.81).abs() < 1e-12, "g = {g:?}");
    }
    assert_eq!(scara::JOINT_NAMES, ["shoulder", "elbow", "quill", "wrist"]);
    assert_eq!(scara::JOINT_TYPES[2], "prismatic");
}

#[test]
fn ik_reaches_a_tool_pose() {
    // The README's call: any (x, y, z, yaw) in reach is a pose of this arm.
    let sol = reach(0.4, 0.2, 0.35, 0.5, [0.0; 4]).unwrap();
    assert!(sol.converged, "{sol:?}");
    assert!(sol.position_error < 1e-6 && sol.orientation_error < 1e-6);
    let t = scara::fk(&sol.q.into());
    let got = [t[0][3], t[1][3], t[2][3], t[1][0].atan2(t[0][0])];
    for (g, w) in got.iter().zip([0.4, 0.2, 0.35, 0.5]) {
        assert!((g - w).abs() < 1e-6, "{got:?}");
    }
    // Out of reach (0.6 m is the longest): reported, not an error.
    let far = reach(0.9, 0.0, 0.3, 0.0, [0.0; 4]).unwrap();
    assert!(!far.converged);
}

#[test]
fn pd_gravity_tick_holds_the_pose() {
    let q_d = [0.4, 0.9, 0.1, -0.3];
    let mut hold = Hold::new(q_d, 30.0);
    // At the target and at rest the command is exactly the gravity torque.
    let tau = hold.tick(0.0, q_d, [0.0; 4]);
    assert_eq!(tau, scara::gravity(&q_d));
    // Closed loop on the generated dynamics from an offset: the error decays.
    let start = State::at_rest(JointVector::from([0.5, 0.8, 0.05, -0.2]));
    let sim = Simulator::new(&Scara, SimConfig::default()).unwrap();
    let mut controller = |t: f64, q: &JointVector<4>, qd: &JointVector<4>| {
        JointVector::from(hold.tick(t, (*q).into(), (*qd).into()))
    };
    let end = sim.run(start, 2.0, &mut controller, |_| {}).unwrap();
    let e = (JointVector::from(q_d) - end.q).amax();
    assert!(e < 1e-6, "error after 2 s: {e}");
}

/// Every macro form agrees with the module generated with every function;
/// the derived functions (from inverse dynamics, or M, C and g) to rounding.
#[test]
fn every_form_matches_the_full_module() {
    let cases = [
        (
            [0.3, -1.1, 0.05, 0.4],
            [0.4, -2.0, 0.3, 1.5],
            [1.0, 0.5, -2.0, 0.2],
            [3.0, -1.0, 2.0, 0.1],
        ),
        (
            [2.0, 0.7, 0.15, -2.0],
            [-1.5, 0.2, 0.0, 0.0],
            [0.0; 4],
            [0.0; 4],
        ),
        (
            [-1.4, 2.2, 0.0, 0.0],
            [0.0; 4],
            [-3.0, 1.0, 0.5, 4.0],
            [1.0, 2.0, -4.0, 0.05],
        ),
    ];
    let close = |a: f64, b: f64, what: &str| {
        assert!(
            (a - b).abs() <= 1e-12 * (1.0 + a.abs()),
            "{what}: {a} vs {b}"
        );
    };
    for (q, qd, qdd, tau) in cases {
        let (q, qd, qdd, tau) = (
            JointVector::from(q),
            JointVector::from(qd),
            JointVector::from(qdd),
            JointVector::from(tau),
        );
        let pose = Scara.fk(&q);
        let jac = Scara.jacobian(&q);
        for (name, fk, jk) in [
            (
                "kinematics_only",
                ScaraKinematics.fk(&q),
                ScaraKinematics.jacobian(&q),
            ),
            ("from_id", ScaraFromId.fk(&q), ScaraFromId.jacobian(&q)),
            (
                "no_id",
                ScaraNoId.fk_jacobian(&q).0,
                ScaraNoId.fk_jacobian(&q).1,
            ),
        ] {
            assert_eq!(fk, pose, "{name}");
            assert_eq!(jk, jac, "{name}");
        }
        let robots: [(&str, &dyn Dynamics<4>); 3] = [
            ("lean", &ScaraLean),
            ("from_id", &ScaraFromId),
            ("no_id", &ScaraNoId),
        ];
        for (name, r) in robots {
            for (a, b) in r.mass_matrix(&q).iter().zip(Scara.mass_matrix(&q).iter()) {
                close(*a, *b, &format!("{name} M"));
            }
            let (c, c_full) = (r.coriolis_matrix(&q, &qd), Scara.coriolis_matrix(&q, &qd));
            for (a, b) in c.iter().zip(c_full.iter()) {
                close(*a, *b, &format!("{name} C"));
            }
            for (a, b) in r.gravity(&q).iter().zip(Scara.gravity(&q).iter()) {
                close(*a, *b, &format!("{name} g"));
            }
            let id = r.inverse_dynamics(&q, &qd, &qdd);
            for (a, b) in id.iter().zip(Scara.inverse_dynamics(&q, &qd, &qdd).iter()) {
                close(*a, *b, &format!("{name} ID"));
            }
            let fd = r.forward_dynamics(&q, &qd, &tau);
            for (a, b) in fd.iter().zip(Scara.forward_dynamics(&q, &qd, &tau).iter()) {
                close(*a, *b, &format!("{name} FD"));
            }
            close(
                r.kinetic_energy(&q, &qd),
                Scara.kinetic_energy(&q, &qd),
                name,
            );
            close(r.potential_energy(&q), Scara.potential_energy(&q), name);
        }
    }
}
