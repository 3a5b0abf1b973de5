// The list of bundled robots. `build.rs` reads this file too (as a module of
// its own), so that what is compiled and what the crate names come from one
// table; it therefore uses nothing outside `core`.

/// A robot bundled with symdyn: its URDF in `generated/robots/`, and how
/// this crate compiles it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BundledRobot {
    /// The name: `symdyn --robot NAME`, and the compiled module's name.
    pub name: &'static str,
    /// The URDF's file name in `generated/robots/`.
    pub file: &'static str,
    /// The URDF text.
    pub urdf: &'static str,
    /// Whether this crate has a compiled module for it (the humanoid's, 114 k
    /// lines, would lengthen every build: it is a URDF only).
    pub compiled: bool,
    /// The tip links the compiled module is generated for, its `TIP_LINKS`
    /// (empty: the URDF's single leaf).
    pub tips: &'static [&'static str],
    /// The tip a command takes when none is named on a robot with several
    /// leaves (hobby5's tool, not its gripper jaw); `None` when the robot
    /// has one leaf, or several of which none is the obvious one.
    pub default_tip: Option<&'static str>,
    /// Whether its base is free (a legged robot, loaded with
    /// `Base::Floating`): the compiled module, if any, has a free-flyer at
    /// the root link.
    pub floating: bool,
    /// Whether the compiled module has the derivatives
    /// (`Builder::derivatives(true)`: `linearize`, iLQR).
    pub derivatives: bool,
}

/// A robot of [`BUNDLED`] with the defaults of a fixed-base arm with one
/// leaf, compiled without the derivatives (the entries below override).
const ARM: BundledRobot = BundledRobot {
    name: "",
    file: "",
    urdf: "",
    compiled: true,
    tips: &[],
    default_tip: None,
    floating: false,
    derivatives: false,
};

/// Every bundled robot, in the order commands list them.
pub const BUNDLED: &[BundledRobot] = &[
    BundledRobot {
        name: "planar2r",
        file: "planar2r.urdf",
        urdf: include_str!("../robots/planar2r.urdf"),
        derivatives: true,
        ..ARM
    },
    BundledRobot {
        name: "ur5e",
        file: "ur5e.urdf",
        urdf: include_str!("../robots/ur5e.urdf"),
        derivatives: true,
        ..ARM
    },
    BundledRobot {
        name: "panda",
        file: "panda.urdf",
        urdf: include_str!("../robots/panda.urdf"),
        derivatives: true,
        ..ARM
    },
    // Without the derivatives, which would double its module to 48 k lines.
    BundledRobot {
        name: "awkward",
        file: "awkward.urdf",
        urdf: include_str!("../robots/awkward.urdf"),
        tips: &["tip_left", "tip_right"],
        ..ARM
    },
    BundledRobot {
        name: "hobby5",
        file: "hobby5.urdf",
        urdf: include_str!("../robots/hobby5.urdf"),
        tips: &["tool"],
        default_tip: Some("tool"),
        ..ARM
    },
    // The derivatives cost about 6 s more CPU to compile (9.4 s against
    // 3.0 s for the module alone, BENCHMARKS.md).
    BundledRobot {
        name: "quadruped",
        file: "quadruped.urdf",
        urdf: include_str!("../robots/quadruped.urdf"),
        tips: &["FR_foot", "FL_foot", "RR_foot", "RL_foot"],
        floating: true,
        derivatives: true,
        ..ARM
    },
    BundledRobot {
        name: "humanoid",
        file: "humanoid.urdf",
        urdf: include_str!("../robots/humanoid.urdf"),
        compiled: false,
        floating: true,
        ..ARM
    },
];
