//! The table of generated functions.
//!
//! Each entry says what a function is called, what it takes, what it
//! returns, how it is documented and which builder computes its outputs;
//! [`lower`](crate::lower) is a loop over the table. Adding a function is one
//! entry here plus its builder, a `fn(&mut Lowering, tip) -> outputs` that asks
//! the [`Lowering`] for what it needs: quantities several functions share
//! (poses, `M`, `Γ`) are built once, on first use.
//!
//! A crate can also emit functions of its own without touching the table,
//! with [`generate_with`](crate::generate_with) and a [`FunctionDef`] of its own.

use nalgebra::Vector3;
use symdyn_algorithms::{AnyJoint, JointModel, Scalar};
use symdyn_model::LinkFrame;

use crate::error::{GenerateError, GenerateErrorKind};
use crate::expr::Id;
use crate::expr::Input;
use crate::kinematics::SymModel;
use crate::params::InertialParams;
use crate::scalar::{Sym, syms};
use crate::signature::{Arg, Dim};
use crate::{
    CoriolisChoice, CoriolisForm, christoffel, crba, energy, forward_dynamics, rnea,
    rnea_derivatives,
};

/// Computes a function's outputs, flattened row-major in the order of its
/// shape; `tip` indexes [`Lowering::tips`] (0 for robot-wide functions).
pub type Build = fn(lowering: &mut Lowering, tip: usize) -> Result<Vec<Id>, GenerateError>;

/// Whether a function exists once per tip or once per robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scope {
    /// One per tip link: `name` for the first tip, `name_<tip>` for each
    /// tip when there are several.
    Tip,
    /// One for the robot.
    Robot,
}

/// What a function needs of the model and the options: [`Needs::met`]
/// decides, for each function of the table and each extra one, whether it
/// is emitted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Needs {
    /// Kinematics only: always emitted.
    Kinematics,
    /// Inertial data: left out with [`Options::dynamics`](crate::Options::dynamics) off.
    Dynamics,
    /// Inertial data of a fixed base (`christoffel`: the Christoffel symbols
    /// of `M` assume `q̇ = v`, which a floating base's quaternion breaks).
    FixedBase,
    /// Inertial data of a floating base (`centroidal_momentum_matrix`):
    /// emitted for a model with a floating base.
    FloatingBase,
    /// The parametric family (regressor, `_with` variants): emitted with
    /// [`Options::parameters`](crate::Options::parameters) on, for a fixed
    /// base.
    Parameters,
    /// Kinematic derivatives (`jacobian_dot`, `tip_bias_acceleration`):
    /// emitted with [`Options::derivatives`](crate::Options::derivatives) on.
    KinematicDerivatives,
    /// Derivatives of the dynamics: emitted with
    /// [`Options::derivatives`](crate::Options::derivatives) on.
    DynamicsDerivatives,
}

impl Needs {
    /// Whether a function with these needs is emitted for `model` (whose
    /// base, fixed or floating, is [`Model::is_floating`](symdyn_model::Model::is_floating))
    /// under `opts`.
    pub fn met(self, model: &symdyn_model::Model, opts: &crate::Options) -> bool {
        let floating = model.is_floating();
        match self {
            Needs::Kinematics => true,
            Needs::Dynamics => opts.dynamics,
            Needs::FixedBase => opts.dynamics && !floating,
            Needs::FloatingBase => opts.dynamics && floating,
            Needs::Parameters => opts.dynamics && opts.parameters && !floating,
            Needs::KinematicDerivatives => opts.derivatives,
            Needs::DynamicsDerivatives => opts.dynamics && opts.derivatives,
        }
    }
}

/// One generated function: its name, signature, documentation and builder.
#[derive(Clone, Copy, Debug)]
pub struct FunctionDef {
    /// The emitted name (per-tip functions get `_<tip>` appended).
    pub name: &'static str,
    /// Once per tip, or once per robot.
    pub scope: Scope,
    /// What the function needs, and so which option leaves it out.
    pub needs: Needs,
    /// The arguments, in order.
    pub args: &'static [Arg],
    /// The return shape: one array shape (empty for a scalar `f64`), or
    /// several for a tuple of arrays.
    pub shape: &'static [&'static [Dim]],
    /// Doc comment lines; `{tip}` becomes the tip link, `{suffix}` the
    /// function's tip suffix. The operation count is appended.
    pub doc: &'static [&'static str],
    /// Computes the outputs.
    pub build: Build,
}

macro_rules! functions {
    ($($(#[$meta:meta])* $variant:ident => $def:tt),* $(,)?) => {
        /// A function of the table, by its emitted name (for [`Options::skip`](crate::Options::skip)).
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum Function {
            $($(#[$meta])* $variant,)*
        }

        impl Function {
            /// Every function, in emission order.
            pub const ALL: &'static [Function] = &[$(Function::$variant),*];
        }

        /// The table: one [`FunctionDef`] per [`Function`], in emission order.
        pub static FUNCTIONS: &[FunctionDef] = &[$(FunctionDef $def),*];
    };
}

const Q: &[Arg] = &[Arg::Q];
const Q_QD: &[Arg] = &[Arg::Q, Arg::Qd];

functions! {
    /// `fk` (and `fk_<tip>`).
    Fk => {
        name: "fk",
        scope: Scope::Tip,
        needs: Needs::Kinematics,
        args: Q,
        shape: &[&[Dim::Lit(4), Dim::Lit(4)]],
        doc: &[" Base → {tip} pose: 4×4 homogeneous matrix, row-major."],
        build: |l, tip| Ok(l.fk(tip).iter().flatten().copied().collect()),
    },
    /// `jacobian` (and `jacobian_<tip>`).
    Jacobian => {
        name: "jacobian",
        scope: Scope::Tip,
        needs: Needs::Kinematics,
        args: Q,
        shape: &[&[Dim::Lit(6), Dim::Nv]],
        doc: &[
            " Geometric Jacobian of {tip}: rows `vx vy vz wx wy wz` (velocity of the",
            " tip origin and angular velocity, both in base axes), one column per joint.",
        ],
        build: |l, tip| Ok(l.jacobian(tip)),
    },
    /// `fk_jacobian` (and `fk_jacobian_<tip>`).
    FkJacobian => {
        name: "fk_jacobian",
        scope: Scope::Tip,
        needs: Needs::Kinematics,
        args: Q,
        shape: &[&[Dim::Lit(4), Dim::Lit(4)], &[Dim::Lit(6), Dim::Nv]],
        doc: &[
            " [`fk{suffix}`] and [`jacobian{suffix}`] of {tip} together, sharing their",
            " common subexpressions (what a Jacobian IK step needs).",
        ],
        build: |l, tip| {
            let mut out: Vec<Id> = l.fk(tip).iter().flatten().copied().collect();
            out.extend(l.jacobian(tip));
            Ok(out)
        },
    },
    /// `mass_matrix`.
    MassMatrix => {
        name: "mass_matrix",
        scope: Scope::Robot,
        needs: Needs::Dynamics,
        args: Q,
        shape: &[&[Dim::Nv, Dim::Nv]],
        doc: &[" Joint-space mass matrix `M(q)` (symmetric positive definite)."],
        build: |l, _| Ok(l.mass_matrix().into_iter().flatten().collect()),
    },
    /// `christoffel`.
    Christoffel => {
        name: "christoffel",
        scope: Scope::Robot,
        needs: Needs::FixedBase,
        args: Q,
        shape: &[&[Dim::Nv, Dim::Nv, Dim::Nv]],
        doc: &[
            " Christoffel symbols of the first kind,",
            " `Γ[i][j][k] = ½(∂m_ij/∂q_k + ∂m_ik/∂q_j − ∂m_jk/∂q_i)`.",
        ],
        build: |l, _| Ok(l.christoffel()),
    },
    /// `coriolis_matrix`.
    CoriolisMatrix => {
        name: "coriolis_matrix",
        scope: Scope::Robot,
        needs: Needs::Dynamics,
        args: Q_QD,
        shape: &[&[Dim::Nv, Dim::Nv]],
        doc: &[
            " Coriolis matrix `C[i][j] = Σ_k Γ[i][j][k]·qd[k]`, so `τ = M q̈ + C q̇ + g` and",
            " `Ṁ − 2C` is skew-symmetric.",
        ],
        build: build_coriolis_matrix,
    },
    /// `gravity`.
    Gravity => {
        name: "gravity",
        scope: Scope::Robot,
        needs: Needs::Dynamics,
        args: Q,
        shape: &[&[Dim::Nv]],
        doc: &[" Gravity torques `g(q) = ∂U/∂q`."],
        build: |l, _| {
            let zeros = vec![l.sm.g.zero(); l.sm.model.nv()];
            Ok(rnea::rnea(&mut l.sm, &zeros, &zeros, &l.gravity))
        },
    },
    /// `inverse_dynamics`.
    InverseDynamics => {
        name: "inverse_dynamics",
        scope: Scope::Robot,
        needs: Needs::Dynamics,
        args: &[Arg::Q, Arg::Qd, Arg::Qdd],
        shape: &[&[Dim::Nv]],
        doc: &[
            " Inverse dynamics `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)`, as an unrolled recursive",
            " Newton-Euler pass.",
        ],
        build: |l, _| {
            let (qd, qdd) = (l.sm.qd.clone(), l.sm.qdd.clone());
            Ok(rnea::rnea(&mut l.sm, &qd, &qdd, &l.gravity))
        },
    },
    /// `forward_dynamics`.
    ForwardDynamics => {
        name: "forward_dynamics",
        scope: Scope::Robot,
        needs: Needs::Dynamics,
        args: &[Arg::Q, Arg::Qd, Arg::Tau],
        shape: &[&[Dim::Nv]],
        doc: &[
            " Forward dynamics `q̈ = M⁻¹ (τ − C q̇ − g)`: unrolled `Lᵀ D L` factorisation of the",
            " generated `M`, no matrix inverse.",
        ],
        build: build_forward_dynamics,
    },
    /// `kinetic_energy`.
    KineticEnergy => {
        name: "kinetic_energy",
        scope: Scope::Robot,
        needs: Needs::Dynamics,
        args: Q_QD,
        shape: &[&[]],
        doc: &[" Kinetic energy `½ q̇ᵀ M q̇`."],
        build: |l, _| Ok(vec![energy::kinetic_energy(&mut l.sm)]),
    },
    /// `potential_energy`.
    PotentialEnergy => {
        name: "potential_energy",
        scope: Scope::Robot,
        needs: Needs::Dynamics,
        args: Q,
        shape: &[&[]],
        doc: &[" Potential energy `U(q)` in the gravity field, zero at the base origin."],
        build: |l, _| Ok(vec![energy::potential_energy(&mut l.sm, &l.gravity)]),
    },
    /// `jacobian_dot` (and `jacobian_dot_<tip>`).
    JacobianDot => {
        name: "jacobian_dot",
        scope: Scope::Tip,
        needs: Needs::KinematicDerivatives,
        args: Q_QD,
        shape: &[&[Dim::Lit(6), Dim::Nv]],
        doc: &[" Time derivative `J̇(q, q̇)` of [`jacobian{suffix}`] of {tip}, rows `vx vy vz wx wy wz`."],
        build: |l, tip| {
            let j = l.jacobian(tip);
            Ok(along_qd(l, &j))
        },
    },
    /// `tip_bias_acceleration` (and `tip_bias_acceleration_<tip>`).
    TipBiasAcceleration => {
        name: "tip_bias_acceleration",
        scope: Scope::Tip,
        needs: Needs::KinematicDerivatives,
        args: Q_QD,
        shape: &[&[Dim::Lit(6)]],
        doc: &[
            " `J̇ q̇` of {tip}: the tip's acceleration at `q̈ = 0` (`ẍ = J q̈ + J̇ q̇`), for",
            " task-space control; linear part of the tip origin, angular, base axes.",
        ],
        build: |l, tip| {
            let j = l.jacobian(tip);
            let jd = along_qd(l, &j);
            let (nv, qd) = (l.sm.model.nv(), l.sm.qd.clone());
            let g = &mut l.sm.g;
            Ok((0..6)
                .map(|r| {
                    let terms: Vec<Id> = (0..nv).map(|c| g.mul(jd[r * nv + c], qd[c])).collect();
                    g.sum(terms)
                })
                .collect())
        },
    },
    /// `gravity_derivatives`.
    GravityDerivatives => {
        name: "gravity_derivatives",
        scope: Scope::Robot,
        needs: Needs::DynamicsDerivatives,
        args: Q,
        shape: &[&[Dim::Nv, Dim::Nv]],
        doc: &[" `∂g/∂q`, row-major `[i][j] = ∂g_i/∂q_j`."],
        build: |l, _| {
            let zeros = vec![l.sm.g.zero(); l.sm.model.nv()];
            let mut dq = inverse_dynamics_derivatives(l, &zeros, &zeros);
            dq.truncate(l.sm.model.nv() * tangent_width(l));
            Ok(dq)
        },
    },
    /// `inverse_dynamics_derivatives`.
    InverseDynamicsDerivatives => {
        name: "inverse_dynamics_derivatives",
        scope: Scope::Robot,
        needs: Needs::DynamicsDerivatives,
        args: &[Arg::Q, Arg::Qd, Arg::Qdd],
        shape: &[&[Dim::Nv, Dim::Nv], &[Dim::Nv, Dim::Nv]],
        doc: &[
            " `(∂τ/∂q, ∂τ/∂q̇)` of [`inverse_dynamics`], row-major `[i][j] = ∂τ_i/∂x_j`",
            " (`∂τ/∂q̈` is [`mass_matrix`]).",
        ],
        build: |l, _| {
            let (qd, qdd) = (l.sm.qd.clone(), l.sm.qdd.clone());
            Ok(inverse_dynamics_derivatives(l, &qd, &qdd))
        },
    },
    /// `forward_dynamics_derivatives`.
    ForwardDynamicsDerivatives => {
        name: "forward_dynamics_derivatives",
        scope: Scope::Robot,
        needs: Needs::DynamicsDerivatives,
        args: &[Arg::Q, Arg::Qd, Arg::Tau],
        shape: &[&[Dim::Nv, Dim::Nv], &[Dim::Nv, Dim::Nv], &[Dim::Nv, Dim::Nv]],
        doc: &[
            " `(∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ)` of [`forward_dynamics`], row-major; `∂q̈/∂τ = M⁻¹`.",
        ],
        build: build_forward_dynamics_derivatives,
    },
    /// `regressor`.
    Regressor => {
        name: "regressor",
        scope: Scope::Robot,
        needs: Needs::Parameters,
        args: &[Arg::Q, Arg::Qd, Arg::Qdd],
        shape: &[&[Dim::Nv, Dim::Params]],
        doc: &[
            " Joint torque regressor `Y(q, q̇, q̈)`: `inverse_dynamics(q, qd, qdd) = Y · PARAMS`,",
            " linear in the inertial parameters (10 per body, see [`PARAMS`]).",
        ],
        build: |l, _| {
            l.armature_note();
            Ok(l.regressor())
        },
    },
    /// `base_regressor`.
    BaseRegressor => {
        name: "base_regressor",
        scope: Scope::Robot,
        needs: Needs::Parameters,
        args: &[Arg::Q, Arg::Qd, Arg::Qdd],
        shape: &[&[Dim::Nv, Dim::BaseParams]],
        doc: &[
            " The regressor's columns of the base parameters: `inverse_dynamics = Y_b · β` with",
            " `β = BASE_MAP · PARAMS` (see [`BASE_PARAMS`]); full column rank.",
        ],
        build: |l, _| {
            l.armature_note();
            let y = l.regressor();
            let cols = l.base_params().columns.clone();
            let p = 10 * l.sm.model.bodies();
            Ok((0..l.sm.model.nv())
                .flat_map(|i| cols.iter().map(move |&c| (i, c)))
                .map(|(i, c)| y[i * p + c])
                .collect())
        },
    },
    /// `inverse_dynamics_with`.
    InverseDynamicsWith => {
        name: "inverse_dynamics_with",
        scope: Scope::Robot,
        needs: Needs::Parameters,
        args: &[Arg::Params, Arg::Q, Arg::Qd, Arg::Qdd],
        shape: &[&[Dim::Nv]],
        doc: &[" [`inverse_dynamics`] for the inertial parameters `params` (layout of [`PARAMS`])."],
        build: |l, _| Ok(l.parametric_id()),
    },
    /// `mass_matrix_with`.
    MassMatrixWith => {
        name: "mass_matrix_with",
        scope: Scope::Robot,
        needs: Needs::Parameters,
        args: &[Arg::Params, Arg::Q],
        shape: &[&[Dim::Nv, Dim::Nv]],
        doc: &[" [`mass_matrix`] for the inertial parameters `params`."],
        build: |l, _| Ok(with_params(l, |l| crba::mass_matrix(&mut l.sm)).into_iter().flatten().collect()),
    },
    /// `gravity_with`.
    GravityWith => {
        name: "gravity_with",
        scope: Scope::Robot,
        needs: Needs::Parameters,
        args: &[Arg::Params, Arg::Q],
        shape: &[&[Dim::Nv]],
        doc: &[" [`gravity`] for the inertial parameters `params`."],
        build: |l, _| {
            let zeros = vec![l.sm.g.zero(); l.sm.model.nv()];
            let gravity = l.gravity;
            Ok(with_params(l, |l| rnea::rnea(&mut l.sm, &zeros, &zeros, &gravity)))
        },
    },
    /// `forward_dynamics_with`.
    ForwardDynamicsWith => {
        name: "forward_dynamics_with",
        scope: Scope::Robot,
        needs: Needs::Parameters,
        args: &[Arg::Params, Arg::Q, Arg::Qd, Arg::Tau],
        shape: &[&[Dim::Nv]],
        doc: &[
            " [`forward_dynamics`] for the inertial parameters `params`; `M(params)` must be",
            " positive definite (it is not checked: parameters are run-time values).",
        ],
        build: build_forward_dynamics_with,
    },
    /// `centroidal_momentum_matrix` (floating base only).
    CentroidalMomentumMatrix => {
        name: "centroidal_momentum_matrix",
        scope: Scope::Robot,
        needs: Needs::FloatingBase,
        args: Q,
        shape: &[&[Dim::Lit(6), Dim::Nv]],
        doc: &[
            " Centroidal momentum matrix `A_G(q)` (Orin & Goswami): `h_G = A_G v` is the",
            " linear momentum and the angular momentum about the centre of mass, world axes,",
            " `[px py pz, kx ky kz]`. From the base rows of `M`, moved to the CoM.",
        ],
        build: |l, _| {
            let m = l.mass_matrix();
            Ok(crate::centroidal::centroidal_momentum_matrix(&mut l.sm, &m))
        },
    },
}

impl Function {
    /// The function's table entry.
    pub fn def(self) -> &'static FunctionDef {
        &FUNCTIONS[self as usize]
    }

    /// The emitted name (`mass_matrix`, ...).
    pub fn name(self) -> &'static str {
        self.def().name
    }
}

impl std::fmt::Display for Function {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Function {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Function::ALL
            .iter()
            .copied()
            .find(|f| f.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = Function::ALL.iter().map(|f| f.name()).collect();
                format!(
                    "unknown function \"{s}\"; functions are: {}",
                    names.join(", ")
                )
            })
    }
}

fn build_coriolis_matrix(l: &mut Lowering, _tip: usize) -> Result<Vec<Id>, GenerateError> {
    if l.sm.model.is_floating() {
        // Christoffel symbols of M assume q̇ = v: the body-level
        // factorisation instead, summed per subtree (the composite form,
        // taken as named) or per body. `lower` refuses the other named forms.
        let composite = crate::coriolis_composite::coriolis_matrix(&mut l.sm);
        if l.coriolis == CoriolisForm::Composite {
            return Ok(composite);
        }
        let body_level = crate::floating_coriolis::coriolis_matrix(&mut l.sm);
        return Ok(l.cheaper(
            (
                "the body-level factorisation summed over subtrees (composite inertias and Coriolis terms)",
                composite,
            ),
            ("the body-level factorisation, body by body", body_level),
        ));
    }
    let form = match l.coriolis {
        CoriolisForm::Auto => l.choose_coriolis().form,
        form => form,
    };
    Ok(coriolis_outputs(l, form))
}

/// `C` in one of the explicit forms.
fn coriolis_outputs(l: &mut Lowering, form: CoriolisForm) -> Vec<Id> {
    match form {
        CoriolisForm::Composite => crate::coriolis_composite::coriolis_matrix(&mut l.sm),
        CoriolisForm::Christoffel | CoriolisForm::Auto => {
            let gamma = l.christoffel();
            christoffel::coriolis_matrix(&mut l.sm, &gamma)
        }
        CoriolisForm::Momentum => {
            let m = l.mass_matrix();
            christoffel::coriolis_matrix_from_momentum(&mut l.sm, &m)
        }
    }
}

fn build_forward_dynamics(l: &mut Lowering, _tip: usize) -> Result<Vec<Id>, GenerateError> {
    let qd = l.sm.qd.clone();
    let zeros = vec![l.sm.g.zero(); l.sm.model.nv()];
    let bias = rnea::rnea(&mut l.sm, &qd, &zeros, &l.gravity);
    let tau = l.sm.tau.clone();
    let rhs: Vec<Id> = tau
        .iter()
        .zip(&bias)
        .map(|(&t, &b)| l.sm.g.sub(t, b))
        .collect();
    let m = l.mass_matrix();
    let x = forward_dynamics::solve_mass_matrix(&mut l.sm, &m, &rhs).map_err(|_| {
        let model = l.sm.model;
        GenerateError::new(
            &model.source,
            "robot",
            GenerateErrorKind::SingularMassMatrix,
            format!(
                "the mass matrix is singular: {}, so forward dynamics cannot be generated; give the links <inertial> elements or generate kinematics only",
                crate::generate::massless_phrase(model)
            ),
        )
        .with_remedy(crate::Setting::Dynamics, "")
    })?;
    forward_dynamics::check_positive_definite(&l.sm, &m).map_err(|bad| {
        let model = l.sm.model;
        let names: Vec<String> = model
            .independent_joints()
            .enumerate()
            .filter(|(k, _)| bad.coordinates.contains(k))
            .map(|(_, j)| format!("\"{}\"", j.name.escape_debug()))
            .collect();
        let q: Vec<String> = bad.q.iter().map(|x| format!("{x:.3}")).collect();
        GenerateError::new(
            &model.source,
            "robot",
            GenerateErrorKind::SingularMassMatrix,
            format!(
                "the mass matrix is not positive definite at q = [{}] (eigenvalues from {:.3e} to {:.3e}; joints {} carry the deficient direction), so forward dynamics cannot be generated; fix the links' <inertial> elements or generate kinematics only",
                q.join(", "),
                bad.eigenvalues.0,
                bad.eigenvalues.1,
                names.join(", ")
            ),
        )
        .with_remedy(crate::Setting::Dynamics, "")
    })?;
    Ok(x)
}

/// `(∂τ/∂q, ∂τ/∂q̇)` at `(q, qd, qdd)`, concatenated: the RSS 2018
/// recursions or forward-mode differentiation of the unrolled RNE, whichever
/// has fewer operations for this robot (noted in the function's docs).
fn inverse_dynamics_derivatives(l: &mut Lowering, qd: &[Id], qdd: &[Id]) -> Vec<Id> {
    if l.sm.model.is_floating() {
        let out = floating_id_derivatives(l, qd, qdd);
        l.notes.push(TANGENT_NOTE.to_string());
        return out;
    }
    let gravity = l.gravity;
    let tau = rnea::rnea(&mut l.sm, qd, qdd, &gravity);
    let forward = jacobian_of(l, &tau, &[Arg::Q, Arg::Qd]);
    let analytic = analytic_id_derivatives(l, qd, qdd);
    l.cheaper(
        ("the RSS 2018 recursions", analytic),
        ("forward-mode differentiation of the unrolled RNE", forward),
    )
}

/// `(∂τ/∂q, ∂τ/∂q̇)` by the RSS 2018 recursions, with `qdd` held fixed (it
/// may be an expression of `q`, as forward dynamics' `q̈` is).
fn analytic_id_derivatives(l: &mut Lowering, qd: &[Id], qdd: &[Id]) -> Vec<Id> {
    let gravity = l.gravity;
    let (mut dq, dqd) = rnea_derivatives::rnea_derivatives(&mut l.sm, qd, qdd, &gravity);
    dq.extend(dqd);
    dq
}

/// `(∂q̈/∂q, ∂q̈/∂q̇, M⁻¹)`: forward-mode differentiation of the unrolled
/// solve, or `∂q̈/∂x = −M⁻¹ ∂τ/∂x` at `q̈ = FD(q, q̇, τ)` with the emitted
/// factorisation of `M`, whichever has fewer operations.
fn build_forward_dynamics_derivatives(
    l: &mut Lowering,
    tip: usize,
) -> Result<Vec<Id>, GenerateError> {
    let fd = build_forward_dynamics(l, tip)?;
    let floating = l.sm.model.is_floating();
    let forward = if floating {
        let mut out = tangent_jacobian(l, &fd);
        out.extend(jacobian_of(l, &fd, &[Arg::Qd, Arg::Tau]));
        out
    } else {
        jacobian_of(l, &fd, &[Arg::Q, Arg::Qd, Arg::Tau])
    };
    let (nv, nq) = (l.sm.model.nv(), tangent_width(l));
    let qd = l.sm.qd.clone();
    let did = if floating {
        floating_id_derivatives(l, &qd, &fd)
    } else {
        analytic_id_derivatives(l, &qd, &fd)
    };
    let m = l.mass_matrix();
    // Columns of −∂τ/∂q, −∂τ/∂q̇ and of the identity, each solved with M.
    let mut columns: Vec<Vec<Id>> = Vec::with_capacity(nq + 2 * nv);
    for (offset, width) in [(0, nq), (nv * nq, nv)] {
        for c in 0..width {
            let rhs: Vec<Id> = (0..nv)
                .map(|r| l.sm.g.neg(did[offset + r * width + c]))
                .collect();
            columns.push(rhs);
        }
    }
    for c in 0..nv {
        let (zero, one) = (l.sm.g.zero(), l.sm.g.one());
        columns.push((0..nv).map(|r| if r == c { one } else { zero }).collect());
    }
    let solved: Vec<Vec<Id>> = columns
        .iter()
        .map(|rhs| {
            forward_dynamics::solve_mass_matrix(&mut l.sm, &m, rhs)
                .expect("forward_dynamics has checked the pivots")
        })
        .collect();
    let mut by_solve = Vec::with_capacity(nv * (nq + 2 * nv));
    let mut start = 0;
    for width in [nq, nv, nv] {
        for r in 0..nv {
            by_solve.extend((start..start + width).map(|c| solved[c][r]));
        }
        start += width;
    }
    if floating {
        let out = l.cheaper(
            ("`−M⁻¹ ∂τ/∂x` with those derivatives of the RNE at `q̈` held fixed and the `Lᵀ D L` factorisation of `M`", by_solve),
            ("forward-mode differentiation of the unrolled `Lᵀ D L` solve", forward),
        );
        l.notes.push(TANGENT_NOTE.to_string());
        return Ok(out);
    }
    Ok(l.cheaper(
        ("`−M⁻¹ ∂τ/∂x` with the RSS 2018 derivatives of the RNE and the `Lᵀ D L` factorisation of `M`", by_solve),
        ("forward-mode differentiation of the unrolled `Lᵀ D L` solve", forward),
    ))
}

/// `(∂τ/∂q, ∂τ/∂q̇)` on a floating base at `q̈ = qdd` held fixed: the RSS
/// 2018 recursions with a free-flyer root, or forward-mode differentiation
/// of the unrolled RNE through `integrate`, whichever has fewer operations
/// (noted in the function's docs).
fn floating_id_derivatives(l: &mut Lowering, qd: &[Id], qdd: &[Id]) -> Vec<Id> {
    let analytic = analytic_id_derivatives(l, qd, qdd);
    let forward = forward_mode_id_derivatives(l, qd, qdd);
    l.cheaper(
        ("the RSS 2018 recursions with a free-flyer root", analytic),
        (
            "forward-mode differentiation of the unrolled RNE through `integrate`",
            forward,
        ),
    )
}

/// The doc note of the floating-base derivatives with respect to `q`.
const TANGENT_NOTE: &str = " Floating base: `∂/∂q` is taken in the tangent space, NV columns, column `j` = `d/dε f(integrate(q, ε e_j))` at `ε = 0` (`symdyn_runtime::free_flyer::integrate`: the base moved by the exponential map of a twist in the base frame).";

/// The number of columns of a derivative with respect to `q`: `nq` on a
/// fixed base (where `nq = nv`), the tangent dimension `nv` on a floating one.
fn tangent_width(l: &Lowering) -> usize {
    if l.sm.model.is_floating() {
        l.sm.model.nv()
    } else {
        l.sm.model.nq()
    }
}

/// How the configuration inputs move along the velocity-sized direction
/// `dir` on a floating base, `d/dε integrate(q, ε dir)` at `ε = 0`: the
/// base position by `R dir_lin` (the base-frame translation in world axes),
/// the quaternion by `½ quat ⊗ (dir_ω, 0)`, each joint coordinate by its
/// rate (mimic joints have no coordinates of their own).
fn tangent_map(l: &mut Lowering, dir: &[Id]) -> std::collections::HashMap<Input, Id> {
    let model = l.sm.model;
    let (q, dir) = (syms(&l.sm.q), syms(dir));
    let mut map = std::collections::HashMap::new();
    l.sm.g.scope(|| {
        let mut rate = [Sym::zero(); 7];
        // Mimic joints have no coordinates of their own.
        for joint in model.independent_joints() {
            let (rq, rv) = (joint.q_range(), joint.v_range());
            AnyJoint::of(joint).tangent(&q[rq.clone()], &dir[rv], &mut rate);
            for (k, &x) in rq.zip(&rate) {
                let input = Input {
                    arg: Arg::Q.id(),
                    index: k as u16,
                };
                map.insert(input, x.0);
            }
        }
    });
    map
}

/// The tangent-space Jacobian of row-major expressions `of` on a floating
/// base, `of.len() × nv` row-major, column `j` along the unit velocity `e_j`.
fn tangent_jacobian(l: &mut Lowering, of: &[Id]) -> Vec<Id> {
    let nv = l.sm.model.nv();
    let cols: Vec<Vec<Id>> = (0..nv)
        .map(|j| {
            let dir: Vec<Id> = (0..nv)
                .map(|k| l.sm.g.constant(if k == j { 1.0 } else { 0.0 }))
                .collect();
            let map = tangent_map(l, &dir);
            l.sm.g.diff_along(of, &map)
        })
        .collect();
    (0..of.len())
        .flat_map(|i| cols.iter().map(move |c| c[i]))
        .collect()
}

/// `(∂τ/∂q, ∂τ/∂q̇)` on a floating base by forward-mode differentiation of
/// the unrolled RNE, `∂/∂q` in the tangent space, with `qdd` held fixed: the
/// RNE is differentiated at the `q̈` inputs, which are then replaced by `qdd`
/// (it may be an expression of `q`, as forward dynamics' `q̈` is).
fn forward_mode_id_derivatives(l: &mut Lowering, qd: &[Id], qdd: &[Id]) -> Vec<Id> {
    let gravity = l.gravity;
    let inputs = l.sm.qdd.clone();
    // Constants (zeros for gravity and bias) need no substitution.
    let direct = qdd == inputs.as_slice() || qdd.iter().all(|&x| l.sm.g.value(x).is_some());
    let at = if direct { qdd.to_vec() } else { inputs.clone() };
    let tau = rnea::rnea(&mut l.sm, qd, &at, &gravity);
    let mut out = tangent_jacobian(l, &tau);
    out.extend(jacobian_of(l, &tau, &[Arg::Qd]));
    if direct {
        return out;
    }
    let with: std::collections::HashMap<Input, Id> = (0..inputs.len())
        .map(|k| {
            (
                Input {
                    arg: Arg::Qdd.id(),
                    index: k as u16,
                },
                qdd[k],
            )
        })
        .collect();
    l.sm.g.substitute(&out, &with)
}

/// `d/dt` of row-major expressions of `q` along `q̇` (forward mode).
fn along_qd(l: &mut Lowering, of: &[Id]) -> Vec<Id> {
    if l.sm.model.is_floating() {
        // On a floating base `q̇ ≠ v`: `q` moves along `d/dt integrate(q, t v)`.
        let v = l.sm.qd.clone();
        let tangent = tangent_map(l, &v);
        return l.sm.g.diff_along(of, &tangent);
    }
    let tangent: std::collections::HashMap<Input, Id> = (0..l.sm.model.nq())
        .map(|k| {
            (
                Input {
                    arg: Arg::Q.id(),
                    index: k as u16,
                },
                l.sm.qd[k],
            )
        })
        .collect();
    l.sm.g.diff_along(of, &tangent)
}

/// The Jacobians of `of` with respect to each argument in `wrt`, one
/// row-major matrix after the other (`[i][j] = ∂of_i/∂arg_j`).
fn jacobian_of(l: &mut Lowering, of: &[Id], wrt: &[Arg]) -> Vec<Id> {
    let mut out = Vec::new();
    for &arg in wrt {
        let n = match arg {
            Arg::Q => l.sm.model.nq(),
            Arg::Params => 10 * l.sm.model.bodies(),
            Arg::Qd | Arg::Qdd | Arg::Tau => l.sm.model.nv(),
        };
        let cols: Vec<Vec<Id>> = (0..n)
            .map(|j| {
                l.sm.g.diff(
                    of,
                    Input {
                        arg: arg.id(),
                        index: j as u16,
                    },
                )
            })
            .collect();
        out.extend((0..of.len()).flat_map(|i| cols.iter().map(move |c| c[i])));
    }
    out
}

/// Runs `f` with the inertial parameters as inputs (`params`), then restores
/// the constants: the parametric functions share the graph, not the caches.
fn with_params<T>(l: &mut Lowering, f: impl FnOnce(&mut Lowering) -> T) -> T {
    let saved = l.sm.params;
    l.sm.params = InertialParams::Inputs;
    let out = f(l);
    l.sm.params = saved;
    out
}

fn build_forward_dynamics_with(l: &mut Lowering, tip: usize) -> Result<Vec<Id>, GenerateError> {
    // The URDF's own parameters must give an invertible M (the same refusal
    // as forward_dynamics); other parameters are the caller's responsibility.
    build_forward_dynamics(l, tip)?;
    let gravity = l.gravity;
    with_params(l, |l| {
        let qd = l.sm.qd.clone();
        let zeros = vec![l.sm.g.zero(); l.sm.model.nv()];
        let bias = rnea::rnea(&mut l.sm, &qd, &zeros, &gravity);
        let tau = l.sm.tau.clone();
        let rhs: Vec<Id> = tau
            .iter()
            .zip(&bias)
            .map(|(&t, &b)| l.sm.g.sub(t, b))
            .collect();
        let m = crba::mass_matrix(&mut l.sm);
        Ok(forward_dynamics::solve_mass_matrix(&mut l.sm, &m, &rhs)
            .expect("a symbolic pivot is never the constant zero"))
    })
}

/// The base parameters of a model (`symdyn_model::params::BaseParams`).
pub use symdyn_model::params::BaseParams;

/// Where the generator built two formulations of a function's outputs and
/// kept the one with fewer operations ([`Lowering::cheaper`]): both, named
/// for people, with their operation counts
/// ([`OpCount::total`](crate::expr::OpCount::total)). Shown as `CHOSEN, N
/// operations against M for OTHER.`, in the function's docs after
/// `Formulation: ` and by `symdyn info`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FormulationChoice {
    /// The formulation taken.
    pub chosen: String,
    /// Its operations.
    pub chosen_ops: usize,
    /// The formulation not taken.
    pub other: String,
    /// Its operations (at least `chosen_ops`).
    pub other_ops: usize,
}

impl std::fmt::Display for FormulationChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}, {} operations against {} for {}.",
            self.chosen, self.chosen_ops, self.other_ops, self.other
        )
    }
}

/// The state of one lowering: the graph, the options the builders need, and
/// the quantities several functions share, each built on first use.
#[derive(Clone)]
pub struct Lowering<'m> {
    /// The model in the graph.
    pub sm: SymModel<'m>,
    /// Gravity, base frame.
    pub gravity: Vector3<f64>,
    /// How the Coriolis matrix is formed.
    pub coriolis: CoriolisForm,
    /// The tip frames; the first is the default.
    pub tips: Vec<LinkFrame>,
    fk: Vec<Option<[[Id; 4]; 4]>>,
    jacobian: Vec<Option<Vec<Id>>>,
    mass_matrix: Option<Vec<Vec<Id>>>,
    christoffel: Option<Vec<Id>>,
    parametric_id: Option<Vec<Id>>,
    regressor: Option<Vec<Id>>,
    base_params: Option<BaseParams>,
    notes: Vec<String>,
    formulations: Vec<FormulationChoice>,
    coriolis_choice: Option<CoriolisChoice>,
}

impl<'m> Lowering<'m> {
    /// A lowering of `sm` for `tips`.
    pub fn new(
        sm: SymModel<'m>,
        gravity: Vector3<f64>,
        coriolis: CoriolisForm,
        tips: Vec<LinkFrame>,
    ) -> Self {
        let n = tips.len();
        Self {
            sm,
            gravity,
            coriolis,
            tips,
            fk: vec![None; n],
            jacobian: vec![None; n],
            mass_matrix: None,
            christoffel: None,
            parametric_id: None,
            regressor: None,
            base_params: None,
            notes: Vec::new(),
            formulations: Vec::new(),
            coriolis_choice: None,
        }
    }

    /// Of two formulations of the same outputs, the one with fewer
    /// operations (the first on a tie), recording the choice
    /// ([`take_formulations`](Self::take_formulations)).
    pub fn cheaper(&mut self, a: (&str, Vec<Id>), b: (&str, Vec<Id>)) -> Vec<Id> {
        let (ca, cb) = (
            self.sm.g.op_count(&a.1).total(),
            self.sm.g.op_count(&b.1).total(),
        );
        let ((chosen, outputs), other, chosen_ops, other_ops) = if ca <= cb {
            (a, b.0, ca, cb)
        } else {
            (b, a.0, cb, ca)
        };
        self.formulations.push(FormulationChoice {
            chosen: chosen.to_string(),
            chosen_ops,
            other: other.to_string(),
            other_ops,
        });
        outputs
    }

    /// The notes of the builders since the last call (doc lines).
    pub fn take_notes(&mut self) -> Vec<String> {
        std::mem::take(&mut self.notes)
    }

    /// The choices of [`cheaper`](Self::cheaper) since the last call, in
    /// the order they were made.
    pub fn take_formulations(&mut self) -> Vec<FormulationChoice> {
        std::mem::take(&mut self.formulations)
    }

    /// The cheaper Coriolis form for this robot ([`CoriolisForm::Auto`]):
    /// each candidate is built in a copy of this lowering, so the graph the
    /// module is emitted from grows only by the form chosen, exactly as if it
    /// had been named.
    pub fn choose_coriolis(&mut self) -> CoriolisChoice {
        if let Some(c) = self.coriolis_choice {
            return c;
        }
        let cost = |form: CoriolisForm| {
            let mut trial = self.clone();
            let c = coriolis_outputs(&mut trial, form);
            trial.sm.g.op_count(&c).total()
        };
        let christoffel_ops = cost(CoriolisForm::Christoffel);
        let momentum_ops = cost(CoriolisForm::Momentum);
        let composite_ops = cost(CoriolisForm::Composite);
        let form = [
            (CoriolisForm::Christoffel, christoffel_ops),
            (CoriolisForm::Momentum, momentum_ops),
            (CoriolisForm::Composite, composite_ops),
        ]
        .into_iter()
        // The first of the cheapest: ties go to the earlier form.
        .min_by_key(|&(_, ops)| ops)
        .expect("three forms")
        .0;
        let choice = CoriolisChoice {
            form,
            christoffel_ops,
            momentum_ops,
            composite_ops,
        };
        self.coriolis_choice = Some(choice);
        choice
    }

    /// What [`Lowering::choose_coriolis`] decided, if it was called.
    pub fn coriolis_choice(&self) -> Option<CoriolisChoice> {
        self.coriolis_choice
    }

    /// `τ(params, q, q̇, q̈)` with the parameters as inputs.
    pub fn parametric_id(&mut self) -> Vec<Id> {
        if self.parametric_id.is_none() {
            let (qd, qdd, gravity) = (self.sm.qd.clone(), self.sm.qdd.clone(), self.gravity);
            let tau = with_params(self, |l| rnea::rnea(&mut l.sm, &qd, &qdd, &gravity));
            self.parametric_id = Some(tau);
        }
        self.parametric_id.clone().expect("just built")
    }

    /// For a model with armature, the doc note of the regressors: the
    /// armature is not a parameter, `τ = Y · PARAMS + a ∘ q̈`.
    fn armature_note(&mut self) {
        let a = self.sm.model.armature_diagonal();
        if a.iter().any(|&x| x != 0.0) {
            let list: Vec<String> = a.iter().map(|x| format!("{x:?}")).collect();
            self.notes.push(format!(
                " The joints' armature is not an inertial parameter: `inverse_dynamics = Y · PARAMS + a ∘ qdd` with `a = [{}]`, the diagonal it adds to the mass matrix.",
                list.join(", ")
            ));
        }
    }

    /// `Y = ∂τ/∂π`, nv × (10 · bodies) row-major: τ is linear in π, so the
    /// derivative is exact and free of π; the armature's `a ∘ q̈` drops out.
    pub fn regressor(&mut self) -> Vec<Id> {
        if self.regressor.is_none() {
            let tau = self.parametric_id();
            let p = 10 * self.sm.model.bodies();
            let cols: Vec<Vec<Id>> = (0..p)
                .map(|k| {
                    let wrt = Input {
                        arg: Arg::Params.id(),
                        index: k as u16,
                    };
                    self.sm.g.diff(&tau, wrt)
                })
                .collect();
            let nv = self.sm.model.nv();
            self.regressor = Some(
                (0..nv)
                    .flat_map(|i| cols.iter().map(move |c| c[i]))
                    .collect(),
            );
        }
        self.regressor.clone().expect("just built")
    }

    /// The base parameters, computed numerically from the regressor (see
    /// [`crate::params::base_params`]).
    pub fn base_params(&mut self) -> &BaseParams {
        if self.base_params.is_none() {
            let y = self.regressor();
            let base = crate::params::base_params(&self.sm, &y);
            self.base_params = Some(base);
        }
        self.base_params.as_ref().expect("just built")
    }

    /// The base parameters if they were computed.
    pub fn computed_base_params(&self) -> Option<&BaseParams> {
        self.base_params.as_ref()
    }

    /// Base → tip pose, 4×4 row-major.
    pub fn fk(&mut self, tip: usize) -> [[Id; 4]; 4] {
        if self.fk[tip].is_none() {
            self.fk[tip] = Some(self.sm.fk(&self.tips[tip]));
        }
        self.fk[tip].expect("just built")
    }

    /// The tip's geometric Jacobian, 6 × nv row-major.
    pub fn jacobian(&mut self, tip: usize) -> Vec<Id> {
        if self.jacobian[tip].is_none() {
            let cols = self.sm.jacobian(&self.tips[tip]);
            let rows = (0..6)
                .flat_map(|r| cols.iter().map(move |c| c[r]))
                .collect();
            self.jacobian[tip] = Some(rows);
        }
        self.jacobian[tip].clone().expect("just built")
    }

    /// `M(q)`, nv × nv.
    pub fn mass_matrix(&mut self) -> Vec<Vec<Id>> {
        if self.mass_matrix.is_none() {
            self.mass_matrix = Some(crba::mass_matrix(&mut self.sm));
        }
        self.mass_matrix.clone().expect("just built")
    }

    /// `Γ(q)`, flattened `i·n² + j·n + k`.
    pub fn christoffel(&mut self) -> Vec<Id> {
        if self.christoffel.is_none() {
            let m = self.mass_matrix();
            self.christoffel = Some(christoffel::christoffel(&mut self.sm, &m));
        }
        self.christoffel.clone().expect("just built")
    }
}
