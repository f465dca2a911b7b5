//! A law from outside the registry, run by `run_with`: one that acts at a distance and keeps a
//! history while the gap stays within its range, reading the time from its context.

use engine::contact::normal::{LinearParams, NormalForce};
use engine::contact::{ContactContext, ContactLaw, LawSpec, NormalModel, PairProperties};
use engine::observe::{Observer, StepView};
use engine::simulation::{run_with, Scene};
use engine::state::{ParticleInit, ParticleState};
use engine::Vec3;

/// An attraction of magnitude F·(1 + (t − t_0)/τ) while the gap is below the range, t_0 the time
/// the pair first came within range (kept in the history).
struct GrowingAttraction {
    force: f64,
    range: f64,
    tau: f64,
}

#[derive(Clone, Copy, Debug, Default, serde::Serialize, serde::Deserialize)]
struct Since {
    born: bool,
    t0: f64,
}

impl NormalForce for GrowingAttraction {
    type Real = f64;
    type History = Since;

    fn force(
        &self,
        _: &PairProperties,
        _overlap: f64,
        _: f64,
        ctx: &ContactContext<'_>,
        h: &mut Since,
    ) -> f64 {
        if !h.born {
            *h = Since {
                born: true,
                t0: ctx.time(),
            };
        }
        -self.force * (1.0 + (ctx.time() - h.t0) / self.tau)
    }

    fn range(&self) -> f64 {
        self.range
    }

    fn swap_bodies(_: &mut Since) {}

    fn elastic_energy(&self, _: &PairProperties, _: f64) -> f64 {
        0.0
    }

    fn stiffness(&self, _: &PairProperties, _: f64) -> f64 {
        0.0
    }
}

struct Gap(f64);

impl Observer for Gap {
    fn observe(&mut self, view: &StepView<'_>) {
        let s = view.state;
        self.0 = (s.position[1] - s.position[0]).norm() - s.radius[0] - s.radius[1];
    }
}

/// Two spheres 0.4 r apart, within the law's range of 0.6 r, pulled together by a force that
/// grows from the time they first interact: s(t) = s₀ − (2F/m)(t²/2 + t³/(6τ)). The skin is
/// 1 nm, so only the range brings the pair into the neighbour list, and the list is rebuilt at
/// almost every step: the history must cross those rebuilds. Losing it, or dropping the pair
/// for its negative overlap, would restart the clock or switch the force off.
#[test]
fn a_law_with_a_range_acts_before_contact_and_keeps_its_history() {
    let r = 5.0e-4;
    let s0 = 0.4 * r;
    let mut particles = ParticleState::default();
    for x in [-(r + 0.5 * s0), r + 0.5 * s0] {
        particles.push_sphere(ParticleInit {
            position: Vec3::new(x, 0.0, 0.0),
            velocity: Vec3::zeros(),
            angular_velocity: Vec3::zeros(),
            radius: r,
            density: 2000.0,
            material: 0,
        });
    }
    let m = particles.mass[0];
    let (dt, steps) = (1.0e-6, 8000);
    let own = NormalModel::Linear(LinearParams {
        stiffness: 1.0,
        damping: None,
        restitution: None,
        limit_force: false,
        restitution_rule: engine::contact::normal::calibrate::RestitutionRule::Realised,
    });
    let mut scene = Scene::new(particles, LawSpec::normal(own), dt, steps);
    scene.skin = Some(1.0e-9);
    let (force, tau) = (1.0e-6, 8.0e-3);
    let law = ContactLaw::normal_only(GrowingAttraction {
        force,
        range: 0.6 * r,
        tau,
    });
    let mut gap = Gap(0.0);
    let stats = run_with(&scene, law, &mut gap).unwrap();
    assert!(stats.neighbor_rebuilds > 100, "{stats:?}");
    let t = steps as f64 * dt;
    let expected = s0 - 2.0 * force / m * (t * t / 2.0 + t.powi(3) / (6.0 * tau));
    assert!(expected > 0.0 && expected < 0.6 * s0, "{expected}");
    assert!(
        ((gap.0 - expected) / (s0 - expected)).abs() < 1e-3,
        "gap {} m, expected {expected} m",
        gap.0
    );
}
