use std::f64::consts::PI;
use symdyn_runtime::trajectory::{Circle, PathOptions, solve_path, path_rates, NullSpace, CartesianPath};
use symdyn_runtime::ik::Task;
use symdyn_runtime::{GenericRobot, JointVector, Kinematics, Model};

#[test]
fn scratch() {
    let m = Model::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/../generated/robots/panda.urdf")).unwrap();
    let robot = GenericRobot::<7>::new(m, None).unwrap();
    let seed = JointVector::<7>::from([0.0, -PI / 4.0, 0.0, -3.0 * PI / 4.0, 0.0, PI / 2.0, PI / 4.0]);
    let c = Circle::default_task(4.0);
    let (lo, hi) = (robot.q_min(), robot.q_max());
    {
        let (pose, j) = robot.fk_jacobian(&seed);
        let x = c.sample(2.0);
        let n = NullSpace { gain: 1.0, lower: lo, upper: hi, progress: c.progress(2.0) };
        let a = path_rates(&Task::Pose, &seed, &pose, &j, &x, None).unwrap();
        let b = path_rates(&Task::Pose, &seed, &pose, &j, &x, Some(&n)).unwrap();
        println!("qd0 {:?}\nqd1 {:?}\nprogress {:?}", a.0.as_slice(), b.0.as_slice(), c.progress(2.0));
    }
    struct Cut(Circle, f64);
    impl CartesianPath for Cut {
        fn duration(&self) -> f64 { self.1 }
        fn sample(&self, t: f64) -> symdyn_runtime::trajectory::CartesianSample { self.0.sample(t) }
        fn progress(&self, t: f64) -> (f64, f64) { self.0.progress(t) }
    }
    for g in [0.0, 5.0] {
        let opts = PathOptions { null_space_gain: g, max_joint_step: 10.0, ..PathOptions::default() };
        let p = solve_path(&robot, &Cut(c, 2.27), &seed, &opts).unwrap();
        for k in (0..p.len()).step_by(250).chain([p.len()-1]) { println!("  g {g} t {:.3} q {:?} sv {:.4}", k as f64*1e-3, p.q[k].iter().map(|x| format!("{x:.3}")).collect::<Vec<_>>(), robot.jacobian(&p.q[k]).singular_values().min()); }
    }
    println!("lo {:?}\nhi {:?}", lo.as_slice(), hi.as_slice());
    let gains: Vec<f64> = std::env::var("GAINS").unwrap_or("0,1,5".into()).split(',').map(|g| g.parse().unwrap()).collect();
    for g in gains {
        let opts = PathOptions { null_space_gain: g, max_joint_step: 10.0, ..PathOptions::default() };
        match solve_path(&robot, &c, &seed, &opts) {
            Ok(p) => {
                let mut worst = (f64::INFINITY, 0, 0);
                for (k, q) in p.q.iter().enumerate() {
                    for i in 0..7 { let m = (q[i]-lo[i]).min(hi[i]-q[i]); if m < worst.0 { worst = (m, i, k); } }
                }
                println!("gain {g}: ok, step max {:.4}, margin {:.4} joint {} sample {}", p.max_joint_step(), worst.0, worst.1, worst.2);
                for k in (0..p.len()).step_by(500) { println!("  t {:.2} q {:?}", k as f64*1e-3, p.q[k].iter().map(|x| format!("{x:.3}")).collect::<Vec<_>>()); }
            }
            Err(e) => println!("gain {g}: {e}"),
        }
    }
}

#[test]
fn reach() {
    use symdyn_runtime::ik::{IkSolver, LevenbergMarquardt};
    let m = Model::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/../generated/robots/panda.urdf")).unwrap();
    let robot = GenericRobot::<7>::new(m, None).unwrap();
    let (lo, hi) = (robot.q_min(), robot.q_max());
    let c = Circle::default_task(4.0);
    let mut rng = symdyn_runtime::ik::SplitMix64::new(7);
    for k in 0..24 {
        let phi = 2.0 * PI * k as f64 / 24.0;
        let target = symdyn_runtime::RigidTransform { rotation: c.rotation, translation: c.point(phi) };
        let mut best = (-1.0f64, JointVector::<7>::zeros());
        let mut nsol = 0;
        for _ in 0..300 {
            let seed = JointVector::<7>::from_fn(|i, _| rng.uniform(lo[i], hi[i]));
            let lm = LevenbergMarquardt { max_restarts: 0, ..LevenbergMarquardt::default() };
            let s = lm.solve(&robot, &target, &seed).unwrap();
            if s.converged {
                nsol += 1;
                let m = (0..7).map(|i| (s.q[i]-lo[i]).min(hi[i]-s.q[i])).fold(f64::INFINITY, f64::min);
                if m > best.0 { best = (m, s.q); }
            }
        }
        println!("phi {:5.1} sols {nsol:3} best margin {:.4} q {:?}", phi.to_degrees(), best.0, best.1.iter().map(|x| format!("{x:.2}")).collect::<Vec<_>>());
    }
}

#[test]
fn shift() {
    let m = Model::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/../generated/robots/panda.urdf")).unwrap();
    let robot = GenericRobot::<7>::new(m, None).unwrap();
    let (lo, hi) = (robot.q_min(), robot.q_max());
    let seed = JointVector::<7>::from([0.0, -PI / 4.0, 0.0, -3.0 * PI / 4.0, 0.0, PI / 2.0, PI / 4.0]);
    for dz in [0.03, 0.04, 0.05, 0.06, 0.08] {
        for dx in [0.0, 0.05] {
        let mut c = Circle::default_task(4.0);
        c.center.z += dz; c.center.x += dx;
        let mut line = format!("dz {dz} dx {dx}:");
        for g in [0.0, 0.3, 1.0, 3.0] {
            let opts = PathOptions { null_space_gain: g, ..PathOptions::default() };
            match solve_path(&robot, &c, &seed, &opts) {
                Ok(p) => {
                    let m = p.q.iter().map(|q| (0..7).map(|i| (q[i]-lo[i]).min(hi[i]-q[i])).fold(f64::INFINITY, f64::min)).fold(f64::INFINITY, f64::min);
                    line += &format!(" g{g}: ok m {m:.3} step {:.4};", p.max_joint_step());
                }
                Err(e) => line += &format!(" g{g}: {};", &e.to_string()[..40]),
            }
        }
        println!("{line}");
        }
    }
}

#[test]
fn grid() {
    let m = Model::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/../generated/robots/panda.urdf")).unwrap();
    let robot = GenericRobot::<7>::new(m, None).unwrap();
    let (lo, hi) = (robot.q_min(), robot.q_max());
    let seed = JointVector::<7>::from([0.0, -PI / 4.0, 0.0, -3.0 * PI / 4.0, 0.0, PI / 2.0, PI / 4.0]);
    for x in [0.4, 0.5, 0.6] { for y in [0.0, -0.05, -0.1, 0.1] { for z in [0.4, 0.5] {
        let mut c = Circle::default_task(4.0);
        c.center = nalgebra::Vector3::new(x, y, z);
        let mut line = format!("c {x} {y} {z}:");
        for g in [0.0, 1.0] {
            let opts = PathOptions { null_space_gain: g, ..PathOptions::default() };
            match solve_path(&robot, &c, &seed, &opts) {
                Ok(p) => {
                    let m = p.q.iter().map(|q| (0..7).map(|i| (q[i]-lo[i]).min(hi[i]-q[i])).fold(f64::INFINITY, f64::min)).fold(f64::INFINITY, f64::min);
                    line += &format!(" g{g}: ok m {m:.3} step {:.4};", p.max_joint_step());
                }
                Err(e) => line += &format!(" g{g}: {};", &e.to_string()[..40]),
            }
        }
        println!("{line}");
    }}}
}
