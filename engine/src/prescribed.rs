//! Prescribed motion: a scene's contact law driven along a given overlap path.
//!
//! For loading–unloading loops of history-dependent laws (Luding's hysteretic law), the two
//! bodies of a scene do not move under their forces; their relative normal position follows a
//! piecewise-linear path δ(t) instead. At every step t_k = t_0 + k·Δt the law is evaluated with
//! δ(t_k), the path's slope over the step that led there as δ̇ (at a corner, the incoming
//! segment's), and the contact's history, exactly as the time step would
//! (same composed law, same history handling: created at first touch, dropped once δ falls to
//! −range, the law's reach, 0 for a contact law).

use crate::contact::StepContext;
use crate::contact::{ContactContext, ContactKinematics, Law, LawVisitor, PairProperties};
use crate::simulation::{RunError, Scene};
use crate::Vec3;

/// One sample of a driven contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathSample {
    pub time: f64,
    pub overlap: f64,
    pub overlap_rate: f64,
    pub normal_force: f64,
}

/// The overlap and its slope at time t on a piecewise-linear path of (t, δ) points.
pub fn path_at(path: &[(f64, f64)], t: f64) -> (f64, f64) {
    let k = path
        .windows(2)
        .position(|w| t < w[1].0)
        .unwrap_or(path.len().saturating_sub(2));
    let (t0, d0) = path[k];
    let (t1, d1) = path[k + 1];
    let slope = (d1 - d0) / (t1 - t0);
    (d0 + slope * (t - t0), slope)
}

/// Drives the contact between the scene's first two particles along `path`, with the scene's
/// law and time step.
pub fn overlap_path(scene: &Scene, path: &[(f64, f64)]) -> Result<Vec<PathSample>, RunError> {
    if scene.particles.len() < 2 || path.len() < 2 {
        return Err(RunError::InvalidScene(
            "a prescribed path needs two particles and two points".into(),
        ));
    }
    struct Driver<'a> {
        scene: &'a Scene,
        path: &'a [(f64, f64)],
    }
    impl LawVisitor for Driver<'_> {
        type Output = Vec<PathSample>;
        fn visit<L: Law + 'static>(self, law: L) -> Vec<PathSample> {
            let s = &self.scene.particles;
            let pair = PairProperties::of_particles(s, 0, 1);
            let (t0, t_end) = (self.path[0].0, self.path[self.path.len() - 1].0);
            let dt = self.scene.dt;
            let steps = ((t_end - t0) / dt).round() as u64;
            let mut history = L::History::default();
            let mut out = Vec::with_capacity(steps as usize + 1);
            let range = law.range();
            for k in 0..=steps {
                let time = t0 + k as f64 * dt;
                // The slope is the one that brought the contact here, that of the step's first
                // half: at a corner of the path, the incoming segment's (as a code that moves a
                // body at the segment's speed and evaluates the force at the end of the step).
                let (overlap, _) = path_at(self.path, time);
                let (_, rate) = path_at(self.path, time - 0.5 * dt);
                let normal_force = if overlap > -range {
                    let kin = ContactKinematics::normal_only(Vec3::x(), overlap, rate);
                    let step = StepContext::at(time, dt);
                    let context = ContactContext {
                        step: &step,
                        a: 0,
                        b: Some(1),
                    };
                    law.evaluate(&kin, &pair, &context, &mut history)
                        .normal_force
                } else {
                    history = L::History::default();
                    0.0
                };
                out.push(PathSample {
                    time,
                    overlap,
                    overlap_rate: rate,
                    normal_force,
                });
            }
            out
        }
    }
    scene.with_law(Driver { scene, path })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn path_interpolates_and_reports_the_segment_slope() {
        let path = [(0.0, 0.0), (1.0, 2.0), (3.0, -2.0)];
        assert_eq!(path_at(&path, 0.5), (1.0, 2.0));
        assert_eq!(path_at(&path, 1.0), (2.0, -2.0));
        assert_eq!(path_at(&path, 3.0), (-2.0, -2.0));
    }
}
