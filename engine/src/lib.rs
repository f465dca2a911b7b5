//! # dembench engine
//!
//! A discrete element method (DEM) engine for granular materials after Stefan Luding's discrete
//! particle model. Spheres move under Newton's and Euler's equations, gravity, planar walls and
//! pairwise contact laws.
//!
//! The module tree follows the physics:
//! - [`state`]: particle state as structure-of-arrays.
//! - [`material`]: materials and the mixing rules for E*, R* and m*.
//! - [`dimension`]: 2D (discs in the x–z plane) or 3D (spheres).
//! - [`boundary`]: periodic boxes (the minimum-image convention).
//! - [`wall`]: infinite planar walls, and how they move ([`wall::control`]: fixed,
//!   strain-controlled, stress-controlled).
//! - [`neighbor`]: the cell list and the Verlet neighbour list.
//! - [`contact`]: contact geometry, the contact laws (one file per law, each with its
//!   parameters), their composition, and the choice of a scene's law ([`contact::select`]).
//! - [`integrate`]: the time integrators (velocity Verlet, symplectic Euler, Gear).
//! - [`timestep`]: the critical and recommended time step of a scene.
//! - [`stability`]: detection of runs that go unstable.
//! - [`observe`]: energies, the contact stress tensor and coordination, and the per-step view
//!   handed to observers.
//! - [`simulation`]: the scene description and the time step, composed once per run.
//! - [`prescribed`]: a contact law driven along a prescribed overlap path (loading loops).
//!
//! The engine does no I/O; the harness turns case files into a [`simulation::Scene`].
//!
//! # Adding a contact law
//!
//! A normal law is one file in `contact/normal/`: its formula and source in the module docs, a
//! parameter struct as a case file gives it (serde `Deserialize`, and `validate()` in
//! [`contact::normal::NormalParams`]), and the law itself ([`contact::normal::NormalForce`]):
//! the force from δ, δ̇, the pair and the step's [`contact::ContactContext`] (t, Δt, the contact's
//! temperature), and, for adhesion at a distance, its [`range`](contact::normal::NormalForce::range).
//! Registering it is one variant in [`contact::NormalModel`] and one line in the `each_normal!`
//! registry of `contact/select.rs`. The case schema takes the new `model = "…"` from there; the
//! harness's backends answer "unsupported" until a mapping is written; its closed form, where it
//! has one, goes into the harness's `reference/`. Friction parts
//! ([`contact::friction::FrictionPart`]) compose the same way, and both say what their history
//! does when the pair's bodies swap places (`swap_bodies`). A history derives serde's
//! `Serialize` and `Deserialize`, so that a checkpoint carries it ([`simulation::checkpoint`]).
//!
//! A law runs before it is registered: compose it by hand and hand it to
//! [`simulation::run_with`]. Here a spring that stiffens with the contact's temperature,
//! k(T) = k₀·T/T₀, joined to sliding friction, makes two spheres at 900 K and 300 K (a contact at
//! 600 K, so k = 2k₀) meet head-on for t_c = π/√(k/m*):
//!
//! ```
//! use engine::contact::friction::{CoulombParams, Off, SlidingFriction};
//! use engine::contact::normal::{LinearParams, NormalForce};
//! use engine::contact::{ContactContext, ContactLaw, LawSpec, NormalModel, PairProperties};
//! use engine::observe::{Observer, StepView};
//! use engine::simulation::{run_with, Scene};
//! use engine::state::{ParticleInit, ParticleState};
//! use engine::Vec3;
//!
//! /// f_n = k₀·(T/T₀)·δ, T the contact's temperature.
//! struct HotSpring {
//!     k0: f64,
//!     t0: f64,
//! }
//!
//! impl NormalForce for HotSpring {
//!     type Real = f64;
//!     type History = ();
//!     fn force(&self, _: &PairProperties, overlap: f64, _: f64, ctx: &ContactContext, _: &mut ()) -> f64 {
//!         let t = ctx.temperature().unwrap_or(self.t0);
//!         self.k0 * t / self.t0 * overlap
//!     }
//!     fn swap_bodies(_: &mut ()) {}
//!     fn elastic_energy(&self, _: &PairProperties, d: f64) -> f64 {
//!         0.5 * self.k0 * d * d
//!     }
//!     fn stiffness(&self, _: &PairProperties, _: f64) -> f64 {
//!         self.k0
//!     }
//! }
//!
//! let law = ContactLaw {
//!     normal: HotSpring { k0: 1000.0, t0: 300.0 },
//!     sliding: SlidingFriction {
//!         spring: CoulombParams { stiffness: 285.7, damping: 0.0, mu_static: 0.5, mu_dynamic: None }
//!             .spring(),
//!     },
//!     rolling: Off,
//!     torsion: Off,
//!     non_negative: false,
//!     compressive_load: false,
//! };
//!
//! let mut particles = ParticleState::default();
//! for (x, v) in [(-5.01e-4, 0.5), (5.01e-4, -0.5)] {
//!     particles.push_sphere(ParticleInit {
//!         position: Vec3::new(x, 0.0, 0.0),
//!         velocity: Vec3::new(v, 0.0, 0.0),
//!         angular_velocity: Vec3::zeros(),
//!         radius: 5.0e-4,
//!         density: 2000.0,
//!         material: 0,
//!     });
//! }
//! particles.temperature = vec![900.0, 300.0];
//! let m_star = particles.mass[0] / 2.0;
//! // The scene's own law is not used by `run_with`.
//! let own = NormalModel::Linear(LinearParams {
//!     stiffness: 1000.0,
//!     damping: None,
//!     restitution: None,
//!     limit_force: false,
//!     restitution_rule: Default::default(),
//! });
//! let scene = Scene::new(particles, LawSpec::normal(own), 1.0e-8, 20_000);
//!
//! /// Counts the steps with the spheres in contact.
//! struct Touching(u64);
//! impl Observer for Touching {
//!     fn observe(&mut self, view: &StepView) {
//!         self.0 += u64::from(view.contacts().count() > 0);
//!     }
//! }
//! let mut touching = Touching(0);
//! run_with(&scene, law, &mut touching).unwrap();
//! let contact_time = touching.0 as f64 * scene.dt;
//! let expected = std::f64::consts::PI / (2.0 * 1000.0 / m_star).sqrt();
//! assert!((contact_time - expected).abs() < 2.0 * scene.dt, "{contact_time} vs {expected}");
//! ```

// `!(x > 0.0)` is used on purpose: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod boundary;
pub mod checkpoint;
pub mod contact;
pub mod dimension;
pub mod integrate;
pub mod material;
pub mod neighbor;
pub mod observe;
pub mod prescribed;
pub mod simulation;
pub mod stability;
pub mod state;
pub mod timestep;
pub mod wall;

/// The vector type used throughout the engine.
pub type Vec3 = nalgebra::Vector3<f64>;
