//! Dynamic parameters at run time: the regressor of any model, its base
//! parameters, payloads, exciting trajectories and least-squares
//! identification.
//!
//! Inverse dynamics is linear in the bodies' inertial parameters,
//! `τ = Y(q, q̇, q̈) π`, with 10 parameters per body
//! `[m, m·cx, m·cy, m·cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]` (inertia about the
//! body frame's origin, body axes; [`symdyn_model::params`]). The joints'
//! armature is not among them: it is known and adds `a ∘ q̈`
//! ([`armature_torque`]), which [`measure`] includes and [`stack_base`] takes
//! out of the measured torques before the fit. Generated code
//! has `regressor` when generated with `--parameters`; this module computes
//! the same matrix for any [`Model`] loaded at run time ([`regressor`]), so a
//! robot can be identified without generating code for it:
//!
//! 1. [`excitation`]: a finite Fourier series within the joint position,
//!    velocity and acceleration limits, the best of a few random draws by
//!    the condition number of the stacked base regressor;
//! 2. measure (or, in simulation, [`measure`]: `τ = Y π_true` plus Gaussian
//!    noise) `q, q̇, q̈, τ` along it;
//! 3. [`least_squares`]: the base parameters `β̂` by weighted least squares
//!    on the stacked base regressor, with their covariance.
//!
//! Everything here allocates (nalgebra `DMatrix`/`DVector`, `Vec`):
//! identification is offline, not part of a control loop. The control-rate
//! path for identified parameters is generated code's `*_with(params, ..)`.
//!
//! ```
//! use nalgebra::{Matrix3, Vector3};
//! use symdyn_runtime::identify::{model_params, regressor, with_payload};
//! use symdyn_runtime::{GenericRobot, Dynamics, Model};
//! let urdf = r#"<robot name="one">
//!   <link name="base"/>
//!   <link name="arm"><inertial><origin xyz="0.5 0 0"/><mass value="2"/>
//!     <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
//!   <joint name="j" type="continuous">
//!     <parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>
//!   </joint></robot>"#;
//! let model = Model::from_urdf_str(urdf, "one.urdf").unwrap();
//! let g = Vector3::new(0.0, 0.0, -9.81);
//! let (q, qd, qdd) = ([0.3], [1.0], [-2.0]);
//! let y = regressor(&model, &g, &q, &qd, &qdd).unwrap(); // 1 × 10
//! let mut pi = model_params(&model);
//! let tau = (&y * nalgebra::DVector::from_column_slice(&pi))[0];
//! let robot = GenericRobot::<1>::new(model.clone(), None).unwrap();
//! let want = robot.inverse_dynamics(&q.into(), &qd.into(), &qdd.into())[0];
//! assert!((tau - want).abs() < 1e-12);
//! // A 1 kg point mass at the arm's tip, (1, 0, 0) in the arm's frame.
//! with_payload(&mut pi, 1.0, Vector3::new(1.0, 0.0, 0.0), Matrix3::zeros()).unwrap();
//! assert_eq!(pi[0], 3.0);
//! ```

use nalgebra::{Matrix3, Vector3};
use thiserror::Error;

use symdyn_model::{Inertia, Model, SpatialInertia};

mod estimate;
mod excitation;
mod regressor;

pub use estimate::{
    Estimate, Measurements, Sample, add_noise, armature_torque, gaussian, least_squares, measure,
    perturbed_masses, prediction_rms, stack_base, torque_rms,
};
pub use excitation::{Excitation, ExcitationSpec, FourierTrajectory, condition_number, excitation};
pub use regressor::{base_columns, base_params, regressor};
pub use symdyn_model::params::{BASE_PARAM_THRESHOLD, BaseParams, model_params, param_name};

/// What identification refuses.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum IdentifyError {
    /// A vector of the wrong length.
    #[error("{what} has {len} entries, expected {expected}")]
    Length {
        /// Which argument.
        what: &'static str,
        /// Its length.
        len: usize,
        /// The length it needs.
        expected: usize,
    },
    /// A parameter vector whose length is not a positive multiple of 10.
    #[error("a parameter vector has 10 entries per body; got {0}")]
    ParamLength(usize),
    /// A non-finite or out-of-range number.
    #[error("{0}")]
    InvalidValue(String),
    /// The model has no moving joint: nothing to identify.
    #[error("the model has no moving joints")]
    NoMovingJoints,
    /// Fewer equations than base parameters.
    #[error(
        "{rows} equations (samples × joints) for {params} base parameters: record more samples"
    )]
    TooFewSamples {
        /// Rows of the stacked regressor.
        rows: usize,
        /// Base parameters to estimate.
        params: usize,
    },
    /// The data do not determine the base parameters.
    #[error(
        "the data do not excite every base parameter (condition number {condition:.3e} of the stacked base regressor): move every joint, with varied velocities and accelerations"
    )]
    NotExciting {
        /// `σ_max / σ_min` of the (weighted) stacked base regressor.
        condition: f64,
    },
}

/// Adds a rigid payload to the **last body**'s parameters (body
/// `params.len() / 10 − 1`, the body of the last moving joint in model
/// order: the tool body of a serial arm).
///
/// - `mass`: kg, finite and non-negative;
/// - `com`: the payload's centre of mass **in the last body's frame**, the
///   frame of the child link of the last moving joint after its motion (for
///   the bundled UR5e `wrist_3_link`, which coincides with `tool0`); use
///   [`with_payload_at`] to give it in another link's frame;
/// - `inertia`: its rotational inertia **about its own centre of mass**, in
///   the last body's axes, kg·m² (zero for a point mass).
///
/// Parameters are additive: `π_b += π(payload)`, the payload's inertia moved
/// to the body origin by the parallel-axis theorem. `params` may be a slice
/// or a fixed array (`&mut [f64; 10 * BODIES]` coerces).
pub fn with_payload(
    params: &mut [f64],
    mass: f64,
    com: Vector3<f64>,
    inertia: Matrix3<f64>,
) -> Result<(), IdentifyError> {
    if params.is_empty() || !params.len().is_multiple_of(10) {
        return Err(IdentifyError::ParamLength(params.len()));
    }
    let body = params.len() / 10 - 1;
    add_rigid_body(params, body, mass, com, inertia)
}

/// [`with_payload`] with the payload given in the frame of `link` (any URDF
/// link moved by a joint, e.g. a `tool0` that sits at an offset from its
/// body): added to the parameters of the body `link` is fixed to.
pub fn with_payload_at(
    model: &Model,
    params: &mut [f64],
    link: &str,
    mass: f64,
    com: Vector3<f64>,
    inertia: Matrix3<f64>,
) -> Result<(), IdentifyError> {
    let frame = model
        .link(link)
        .map_err(|e| IdentifyError::InvalidValue(e.to_string()))?;
    let Some(body) = frame.body else {
        return Err(IdentifyError::InvalidValue(format!(
            "link \"{}\" is fixed to the root: a payload there does not move",
            link.escape_debug()
        )));
    };
    if params.len() != 10 * model.bodies() {
        return Err(IdentifyError::Length {
            what: "params",
            len: params.len(),
            expected: 10 * model.bodies(),
        });
    }
    // Link frame → body frame: the offset is body → link, as a pose of the
    // link in the body.
    let t = &frame.offset;
    add_rigid_body(
        params,
        body,
        mass,
        t.transform_point(&com),
        t.rotation * inertia * t.rotation.transpose(),
    )
}

/// `model` carrying a rigid payload in the frame of `link` (as in
/// [`with_payload_at`]): the inertia of the body `link` is fixed to becomes
/// that body's plus the payload's, the other bodies are unchanged. A plant
/// with a load its controller's model does not know
/// (`GenericRobot::new(model_with_payload_at(..)?, tip)`).
pub fn model_with_payload_at(
    model: &Model,
    link: &str,
    mass: f64,
    com: Vector3<f64>,
    inertia: Matrix3<f64>,
) -> Result<Model, IdentifyError> {
    let mut params = model_params(model);
    with_payload_at(model, &mut params, link, mass, com, inertia)?;
    // `with_payload_at` refused a link without a body.
    let body = model
        .link(link)
        .ok()
        .and_then(|f| f.body)
        .expect("with_payload_at checked the link");
    let p: [f64; 10] = params[10 * body..10 * body + 10]
        .try_into()
        .expect("10 parameters per body");
    let s = SpatialInertia::from_params(&p);
    // Back to (m, c, I_c): I_c = I_o − m (|c|² 1 − c cᵀ).
    let c = if s.mass > 0.0 {
        s.first_moment / s.mass
    } else {
        Vector3::zeros()
    };
    let shift = (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * s.mass;
    let mut out = model.clone();
    out.joints[body].inertia = Inertia {
        mass: s.mass,
        com: c,
        inertia: s.rotational - shift,
    };
    Ok(out)
}

/// Adds the rigid body (`mass`, centre of mass `com` and inertia about it,
/// both in body `body`'s frame) to body `body`'s parameters.
fn add_rigid_body(
    params: &mut [f64],
    body: usize,
    mass: f64,
    com: Vector3<f64>,
    inertia: Matrix3<f64>,
) -> Result<(), IdentifyError> {
    if !(mass.is_finite() && mass >= 0.0) {
        return Err(IdentifyError::InvalidValue(format!(
            "payload mass must be finite and non-negative, got {mass}"
        )));
    }
    if !com.iter().chain(inertia.iter()).all(|x| x.is_finite()) {
        return Err(IdentifyError::InvalidValue(
            "payload centre of mass and inertia must be finite".into(),
        ));
    }
    let added = SpatialInertia::from(&Inertia { mass, com, inertia }).to_params();
    for (p, a) in params[10 * body..10 * body + 10].iter_mut().zip(added) {
        *p += a;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two links on pitch joints, 0.5 m apart, with a `tool` frame 0.2 m
    /// beyond the second joint (fixed to the second body).
    fn two_link() -> Model {
        let urdf = r#"<robot name="two"><link name="base"/>
          <link name="a"><inertial><origin xyz="0.25 0 0"/><mass value="2"/>
            <inertia ixx="0.01" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial></link>
          <link name="b"><inertial><origin xyz="0.1 0 0"/><mass value="1"/>
            <inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
          <link name="tool"/>
          <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
            <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
          <joint name="j2" type="revolute"><parent link="a"/><child link="b"/>
            <origin xyz="0.5 0 0"/><axis xyz="0 1 0"/>
            <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
          <joint name="t" type="fixed"><parent link="b"/><child link="tool"/>
            <origin xyz="0.2 0 0"/></joint></robot>"#;
        Model::from_urdf_str(urdf, "two.urdf").unwrap()
    }

    #[test]
    fn a_model_with_a_payload_has_the_payload_parameters() {
        let model = two_link();
        let com = Vector3::new(0.05, 0.0, 0.01);
        let inertia = Matrix3::from_diagonal(&Vector3::new(1e-3, 2e-3, 3e-3));
        let heavier = model_with_payload_at(&model, "tool", 0.7, com, inertia).unwrap();
        let mut want = model_params(&model);
        with_payload_at(&model, &mut want, "tool", 0.7, com, inertia).unwrap();
        let got = model_params(&heavier);
        for (k, (g, w)) in got.iter().zip(&want).enumerate() {
            assert!((g - w).abs() < 1e-14, "{}: {g} against {w}", param_name(k));
        }
        // The first body is untouched, bit for bit.
        assert_eq!(heavier.joints[0].inertia, model.joints[0].inertia);
        assert_eq!(heavier.joints[1].inertia.mass, 1.7);
    }

    #[test]
    fn a_payload_on_the_root_is_refused() {
        let model = two_link();
        let e = model_with_payload_at(&model, "base", 1.0, Vector3::zeros(), Matrix3::zeros());
        assert!(matches!(e, Err(IdentifyError::InvalidValue(_))), "{e:?}");
        let e = model_with_payload_at(&model, "tool", -1.0, Vector3::zeros(), Matrix3::zeros());
        assert!(matches!(e, Err(IdentifyError::InvalidValue(_))), "{e:?}");
    }
}
