//! What a contact law sees besides the two bodies' kinematics: the time, the time step and the
//! scene's per-particle fields.
//!
//! The engine makes one [`StepContext`] per force evaluation and hands every contact a
//! [`ContactContext`] that adds the contact's own bodies. A law that does not read it pays
//! nothing: the context is a few words on the stack, and the compiler drops what the law never
//! touches.
//!
//! - t [s]: the time the positions of the evaluation belong to (t = n·Δt after step n; the forces
//!   of velocity Verlet's second half kick are those at t_{n+1}).
//! - Δt [s]: the run's time step; the friction springs advance by v·Δt.
//! - temperature [K]: per particle, when the scene has a temperature field (empty otherwise). A
//!   contact's temperature is the mean of its two particles', or the particle's against a wall.

/// The context of one force evaluation.
#[derive(Clone, Copy, Debug)]
pub struct StepContext<'a> {
    /// t [s].
    pub time: f64,
    /// Δt [s].
    pub dt: f64,
    /// T [K] per particle, indexed like the particle state; empty when the scene has none.
    pub temperature: &'a [f64],
}

impl StepContext<'static> {
    /// A context at time t with time step Δt and no per-particle field.
    pub fn at(time: f64, dt: f64) -> Self {
        StepContext {
            time,
            dt,
            temperature: &[],
        }
    }
}

/// The context of one contact: its step's, and which bodies it joins.
#[derive(Clone, Copy, Debug)]
pub struct ContactContext<'a> {
    pub step: &'a StepContext<'a>,
    /// The first body, always a particle.
    pub a: usize,
    /// The second body: a particle, or `None` for a wall.
    pub b: Option<usize>,
}

impl ContactContext<'_> {
    /// t [s].
    #[inline(always)]
    pub fn time(&self) -> f64 {
        self.step.time
    }

    /// Δt [s].
    #[inline(always)]
    pub fn dt(&self) -> f64 {
        self.step.dt
    }

    /// The contact's temperature [K], when the scene has a temperature field: the mean of the two
    /// particles', or the particle's own against a wall.
    #[inline(always)]
    pub fn temperature(&self) -> Option<f64> {
        let t = self.step.temperature;
        let ta = *t.get(self.a)?;
        Some(match self.b {
            Some(b) => 0.5 * (ta + t[b]),
            None => ta,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_contact_temperature_is_the_mean_of_its_particles() {
        let field = [300.0, 500.0, 900.0];
        let step = StepContext {
            time: 1.0,
            dt: 1e-6,
            temperature: &field,
        };
        let pair = ContactContext {
            step: &step,
            a: 0,
            b: Some(2),
        };
        assert_eq!(pair.temperature(), Some(600.0));
        let wall = ContactContext {
            step: &step,
            a: 1,
            b: None,
        };
        assert_eq!(wall.temperature(), Some(500.0));
        let none = StepContext::at(0.0, 1e-6);
        let bare = ContactContext {
            step: &none,
            a: 0,
            b: Some(1),
        };
        assert_eq!(bare.temperature(), None);
        assert_eq!((pair.time(), pair.dt()), (1.0, 1e-6));
    }
}
