//! The critical and the recommended time step of a scene.
//!
//! Velocity Verlet on an undamped linear spring is stable for Δt < 2/ω with ω = √(k/m*)
//! (physics.md §5). For a scene the stiffest contact is taken: the smallest reduced mass, and the
//! law's stiffness dF/dδ at the largest overlap the scene can reach. That overlap comes from an
//! energy balance, ½·m*·v² = ∫₀^δ f_n(s) ds, with v an upper bound of the impact speed: twice
//! the fastest particle plus the free-fall speed over the scene's extent. For the linear law the
//! overlap does not matter; for Hertz it gives the tangent stiffness 2·E*·√(R*·δ_max).
//!
//! The recommendation is t_c/50 (MercuryDPM's rule, physics.md §2.5), with t_c = π/ω.

use crate::contact::StepContext;
use crate::contact::{ContactContext, ContactKinematics, Law, LawVisitor, PairProperties};
use crate::material::reduced_mass;
use crate::simulation::{RunError, Scene};
use crate::Vec3;

/// Advice on the time step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeStepAdvice {
    /// 2/ω of the stiffest contact [s]: above this the integration is unstable.
    pub critical: f64,
    /// t_c/50 of the stiffest contact [s].
    pub recommended: f64,
    /// The stiffness dF/dδ used [N/m].
    pub stiffness: f64,
    /// The reduced mass used [kg].
    pub reduced_mass: f64,
    /// The impact-speed bound used [m/s].
    pub impact_speed: f64,
}

/// Computes the time-step advice of a scene. `None` when the scene has no possible contact.
pub fn advise(scene: &Scene) -> Result<Option<TimeStepAdvice>, RunError> {
    struct Advisor<'a>(&'a Scene);
    impl LawVisitor for Advisor<'_> {
        type Output = Option<TimeStepAdvice>;
        fn visit<L: Law + 'static>(self, law: L) -> Self::Output {
            advise_with(self.0, &law)
        }
    }
    scene.with_law(Advisor(scene))
}

fn advise_with<L: Law>(scene: &Scene, law: &L) -> Option<TimeStepAdvice> {
    let s = &scene.particles;
    if s.is_empty() {
        return None;
    }
    let speed = impact_speed(scene);
    let mut masses = s.mass.clone();
    masses.sort_by(f64::total_cmp);
    let mut radii = s.radius.clone();
    radii.sort_by(f64::total_cmp);
    let r_max = *radii.last()?;
    let mut materials = s.material.clone();
    materials.sort_unstable();
    materials.dedup();
    let mut candidates: Vec<PairProperties> = Vec::new();
    // Every partner combination, with the least mass and the largest radius of the scene: the
    // stiffest and lightest contact any pair of these partners can form.
    if s.len() >= 2 {
        let m = reduced_mass(masses[0], masses[1]);
        let r = radii[radii.len() - 1] * radii[radii.len() - 2]
            / (radii[radii.len() - 1] + radii[radii.len() - 2]);
        for &a in &materials {
            for &b in &materials {
                candidates.push(PairProperties {
                    reduced_mass: m,
                    reduced_radius: r,
                    partner_a: a,
                    partner_b: b,
                    frictionless: false,
                    wall: false,
                });
            }
        }
    }
    for wall in &scene.walls {
        for &a in &materials {
            candidates.push(PairProperties {
                reduced_mass: masses[0],
                reduced_radius: r_max * wall.reduced_radius_factor,
                partner_a: a,
                partner_b: wall.partner,
                frictionless: wall.frictionless,
                wall: true,
            });
        }
    }
    candidates.sort_by(|p, q| {
        (p.partner_a, p.partner_b, p.reduced_mass.to_bits()).cmp(&(
            q.partner_a,
            q.partner_b,
            q.reduced_mass.to_bits(),
        ))
    });
    candidates.dedup();
    candidates
        .iter()
        .map(|pair| {
            let overlap = impact_overlap(law, pair, speed, r_max, scene.dt);
            let stiffness = law.stiffness(pair, overlap);
            let omega = (stiffness / pair.reduced_mass).sqrt();
            TimeStepAdvice {
                critical: 2.0 / omega,
                recommended: std::f64::consts::PI / omega / 50.0,
                stiffness,
                reduced_mass: pair.reduced_mass,
                impact_speed: speed,
            }
        })
        .min_by(|a, b| a.critical.total_cmp(&b.critical))
}

/// An upper bound of the impact speed: twice the fastest particle (two particles meeting head
/// on) plus the free-fall speed over the extent of the particles and wall points.
pub fn impact_speed(scene: &Scene) -> f64 {
    let s = &scene.particles;
    let v_max = s.velocity.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let fall = (2.0 * scene.gravity.norm() * scene.extent()).sqrt();
    (2.0 * v_max + fall).max(1.0e-3)
}

/// The overlap δ at which the elastic work ∫₀^δ f_n equals ½·m*·v², found by bisection; capped
/// at the radius.
fn impact_overlap<L: Law>(law: &L, pair: &PairProperties, speed: f64, radius: f64, dt: f64) -> f64 {
    let target = 0.5 * pair.reduced_mass * speed * speed;
    let step = StepContext::at(0.0, dt);
    let context = ContactContext {
        step: &step,
        a: 0,
        b: Some(1),
    };
    let work = |delta: f64| {
        // Simpson's rule on the elastic force (zero approach speed, fresh history).
        let n = 64;
        let h = delta / n as f64;
        let f = |s: f64| {
            if s <= 0.0 {
                return 0.0;
            }
            let kin = ContactKinematics::normal_only(Vec3::x(), s, 0.0);
            law.evaluate(&kin, pair, &context, &mut L::History::default())
                .normal_force
        };
        let mut sum = f(0.0) + f(delta);
        for k in 1..n {
            sum += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
        }
        sum * h / 3.0
    };
    if work(radius) <= target {
        return radius;
    }
    let (mut lo, mut hi) = (0.0, radius);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if work(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}
