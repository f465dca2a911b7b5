//! How a wall moves: fixed, strain-controlled (a prescribed displacement) or stress-controlled
//! (a wall of mass M pushed by a pressure against the particles).
//!
//! A wall moves along its own normal n (pointing at the particles); s(t) is its displacement
//! from its initial point p₀, positive towards the particles: p(t) = p₀ + s(t)·n.
//!
//! **Strain control** (Luding's biaxial box, IJSS 41 (2004) 5821, §2): the cosine profile
//! z(t) = z_f + (z₀ − z_f)/2·(1 + cos ωt), with ω = π/T, starts and stops smoothly; it is
//! s(t) = s_f/2·(1 − cos ωt) for t ≤ T and s_f after. The ramp moves at constant speed,
//! s(t) = v·t, for t ≤ T.
//!
//! **Cyclic strain control** (the cyclic triaxial test): a cosine ramp over T_r to the cycles'
//! low point s_lo, then N cycles of period T between s_lo and s_lo + 2A, back at s_lo after
//! each. With u = (t − T_r)/T the phase, the cosine wave is s = s_lo + A·(1 − cos 2πu), the
//! triangle wave s = s_lo + 2A·(1 − |1 − 2·frac(u)|) (constant speed ±4A/T). Every cycle is a
//! loading branch (first half) and an unloading one (second half); the wall stays at s_lo
//! after the N-th.
//!
//! **Stress control**: M·s̈ = p(t)·A + F·n − γ·ṡ, where F is the force the particles exert on
//! the wall (F·n < 0 while they push it back), p·A the load pushing the wall into the packing and
//! γ a viscous damping. The area A is constant or the product of the current spans between
//! pairs of opposite walls (times a depth, the unit thickness in 2D), so a box side carries the
//! pressure over its current size. The wall is integrated with velocity Verlet, like the
//! particles: half kick and drift before the forces, half kick after them; the damping sees the
//! half-step velocity. The pressure is constant, a linear ramp, or cycles
//! ([`Pressure::Cyclic`]): the load-controlled cyclic triaxial test, p(t) = p₀ + the
//! [`Cycles`] program in Pa (a cosine ramp to p₀ + p_lo, then N cycles up to p₀ + p_lo + 2A).
//!
//! **Stages.** A run may change its walls' controls at chosen steps ([`WallStage`]): from
//! stage start t_s on, a prescribed motion is s(t) = s(t_s) + s_stage(t − t_s) and a pressure
//! program p(t − t_s) restarts, so each stage's profile starts from where the wall is. A
//! stress-controlled wall keeps its speed across the change; a wall that turns prescribed or
//! fixed takes its stage's speed (zero at a cosine profile's start).

use super::Wall;
use crate::Vec3;

/// A prescribed displacement s(t) along the wall normal.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum WallMotion {
    /// s(t) = s_f/2·(1 − cos(πt/T)) for t ≤ T, s_f after.
    Cosine { displacement: f64, duration: f64 },
    /// s(t) = v·min(t, T).
    Ramp { velocity: f64, duration: f64 },
    /// A cosine ramp to `low` [m] over `ramp` [s], then `cycles` cycles of `period` [s]
    /// between `low` and `low + 2·amplitude`.
    Cyclic(Cycles),
}

/// The shape of a cyclic wall's wave.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Wave {
    /// s = s_lo + A·(1 − cos 2πu): smooth reversals.
    Cosine,
    /// s = s_lo + 2A·(1 − |1 − 2·frac u|): constant speed, sharp reversals.
    Triangle,
}

/// The parameters of [`WallMotion::Cyclic`].
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Cycles {
    /// s_lo [m], reached by a cosine ramp.
    pub low: f64,
    /// T_r [s] (0: the cycles start at once, from s_lo = 0).
    pub ramp: f64,
    /// A [m]: half the swing.
    pub amplitude: f64,
    /// T [s].
    pub period: f64,
    pub cycles: u32,
    pub wave: Wave,
}

impl Cycles {
    /// The end of the last cycle, T_r + N·T [s].
    pub fn end(&self) -> f64 {
        self.ramp + f64::from(self.cycles) * self.period
    }

    /// The phase u = (t − T_r)/T of a time within the cycles, `None` outside them.
    fn phase(&self, t: f64) -> Option<f64> {
        (t >= self.ramp && t < self.end()).then(|| (t - self.ramp) / self.period)
    }

    fn ramp_motion(&self) -> WallMotion {
        WallMotion::Cosine {
            displacement: self.low,
            duration: self.ramp,
        }
    }

    /// The program's value at t: a displacement [m] of a strain-controlled wall, or the
    /// pressure change [Pa] of a stress-controlled one ([`Pressure::Cyclic`]).
    pub fn value(&self, t: f64) -> f64 {
        if t < self.ramp {
            return self.ramp_motion().displacement(t);
        }
        let Some(u) = self.phase(t) else {
            return self.low;
        };
        let swing = match self.wave {
            Wave::Cosine => self.amplitude * (1.0 - (std::f64::consts::TAU * u).cos()),
            Wave::Triangle => 2.0 * self.amplitude * (1.0 - (1.0 - 2.0 * u.fract()).abs()),
        };
        self.low + swing
    }

    /// d[`Cycles::value`]/dt.
    pub fn rate(&self, t: f64) -> f64 {
        if t < self.ramp {
            return self.ramp_motion().speed(t);
        }
        let Some(u) = self.phase(t) else {
            return 0.0;
        };
        let w = std::f64::consts::TAU / self.period;
        match self.wave {
            Wave::Cosine => self.amplitude * w * (w * (t - self.ramp)).sin(),
            Wave::Triangle => {
                let v = 4.0 * self.amplitude / self.period;
                if u.fract() < 0.5 {
                    v
                } else {
                    -v
                }
            }
        }
    }
}

impl WallMotion {
    /// s(t) [m].
    pub fn displacement(&self, t: f64) -> f64 {
        match *self {
            WallMotion::Cosine {
                displacement,
                duration,
            } => {
                let phase = std::f64::consts::PI * (t / duration).clamp(0.0, 1.0);
                0.5 * displacement * (1.0 - phase.cos())
            }
            WallMotion::Ramp { velocity, duration } => velocity * t.clamp(0.0, duration),
            WallMotion::Cyclic(c) => c.value(t),
        }
    }

    /// ṡ(t) [m/s].
    pub fn speed(&self, t: f64) -> f64 {
        match *self {
            WallMotion::Cosine {
                displacement,
                duration,
            } => {
                if !(0.0..=duration).contains(&t) {
                    return 0.0;
                }
                let omega = std::f64::consts::PI / duration;
                0.5 * displacement * omega * (omega * t).sin()
            }
            WallMotion::Ramp { velocity, duration } => {
                if (0.0..duration).contains(&t) {
                    velocity
                } else {
                    0.0
                }
            }
            WallMotion::Cyclic(c) => c.rate(t),
        }
    }
}

/// The pressure p(t) on a stress-controlled wall.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Pressure {
    /// p [Pa].
    Constant(f64),
    /// Linear from `from` to `to` over `duration`, constant after.
    Ramp { from: f64, to: f64, duration: f64 },
    /// Stress-controlled cycles (the cyclic triaxial test under load control):
    /// p(t) = `from` + the cycles' value, a cosine ramp from `from` to `from + cycles.low`,
    /// then `cycles.cycles` cycles between `from + low` and `from + low + 2·amplitude` [Pa].
    Cyclic { from: f64, cycles: Cycles },
}

impl Pressure {
    /// p(t) [Pa].
    pub fn at(&self, t: f64) -> f64 {
        match *self {
            Pressure::Constant(p) => p,
            Pressure::Ramp { from, to, duration } => {
                from + (to - from) * (t / duration).clamp(0.0, 1.0)
            }
            Pressure::Cyclic { from, cycles } => from + cycles.value(t),
        }
    }
}

/// The area a pressure acts on.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum WallArea {
    /// A [m²].
    Constant(f64),
    /// depth × Π over the pairs of the distance between the two walls, (p_b − p_a)·n_a.
    Spans { pairs: Vec<[usize; 2]>, depth: f64 },
}

impl WallArea {
    /// A [m²] for the walls' current positions.
    pub fn of(&self, walls: &[Wall]) -> f64 {
        match self {
            WallArea::Constant(a) => *a,
            WallArea::Spans { pairs, depth } => pairs.iter().fold(*depth, |acc, [a, b]| {
                let (wa, wb) = (&walls[*a], &walls[*b]);
                acc * (wb.point - wa.point).dot(&wa.normal)
            }),
        }
    }
}

/// A stress-controlled wall.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StressControl {
    pub pressure: Pressure,
    /// M [kg].
    pub mass: f64,
    /// γ [kg/s].
    pub damping: f64,
    pub area: WallArea,
}

/// How one wall moves.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum WallControl {
    #[default]
    Fixed,
    /// Strain control: a prescribed displacement.
    Prescribed(WallMotion),
    /// Stress control.
    Stress(StressControl),
}

impl WallControl {
    /// Whether the wall is stress-controlled with cycles of pressure ([`Pressure::Cyclic`]).
    pub fn cycles_pressure(&self) -> bool {
        matches!(self, WallControl::Stress(s) if matches!(s.pressure, Pressure::Cyclic { .. }))
    }
}

/// The walls' controls from a step on: after `start_step` steps, at t_s = `start_step`·Δt,
/// every wall takes its entry of `controls` (missing entries are fixed walls).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WallStage {
    pub start_step: u64,
    pub controls: Vec<WallControl>,
}

/// The moving state of the walls of a running simulation.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct WallDrive {
    /// Initial points p₀.
    origin: Vec<Vec3>,
    /// s and ṡ per wall.
    displacement: Vec<f64>,
    speed: Vec<f64>,
    /// s at the start of the current stage, and that start t_s [s].
    base: Vec<f64>,
    stage_start: f64,
    /// Whether any wall moves; a scene of fixed walls skips all of this.
    active: bool,
}

impl WallDrive {
    /// The drive of walls at their initial points.
    pub fn new(walls: &[Wall], controls: &[WallControl]) -> Self {
        WallDrive {
            origin: walls.iter().map(|w| w.point).collect(),
            displacement: vec![0.0; walls.len()],
            speed: vec![0.0; walls.len()],
            base: vec![0.0; walls.len()],
            stage_start: 0.0,
            active: controls.iter().any(|c| *c != WallControl::Fixed),
        }
    }

    /// The drive of walls whose controls change at `stages`: active if any stage moves a wall.
    pub fn staged(walls: &[Wall], controls: &[WallControl], stages: &[WallStage]) -> Self {
        let mut drive = WallDrive::new(walls, controls);
        drive.active |= stages
            .iter()
            .any(|s| s.controls.iter().any(|c| *c != WallControl::Fixed));
        drive
    }

    /// Starts a stage at time t: each wall's profile now runs from its current displacement;
    /// walls that are not stress-controlled in the new stage stop (a prescribed motion sets its
    /// own speed on the next step).
    pub fn begin_stage(&mut self, walls: &mut [Wall], controls: &[WallControl], t: f64) {
        self.base.clone_from(&self.displacement);
        self.stage_start = t;
        for (k, w) in walls.iter_mut().enumerate() {
            if !matches!(controls[k], WallControl::Stress(_)) {
                self.speed[k] = 0.0;
                w.velocity = Vec3::zeros();
            }
        }
    }

    /// Whether any wall moves.
    pub fn is_active(&self) -> bool {
        self.active
    }

    /// s [m] of wall k.
    pub fn displacement(&self, k: usize) -> f64 {
        self.displacement[k]
    }

    /// s̈ of stress-controlled wall k at time t: (p·A + F·n − γ·ṡ)/M, F the particles' force on
    /// the wall.
    fn acceleration(
        &self,
        walls: &[Wall],
        k: usize,
        c: &StressControl,
        force: &Vec3,
        t: f64,
    ) -> f64 {
        let load =
            c.pressure.at(t - self.stage_start) * c.area.of(walls) + force.dot(&walls[k].normal);
        (load - c.damping * self.speed[k]) / c.mass
    }

    /// Step 1, from t to t + Δt: prescribed walls go to s(t + Δt) with the mid-step speed;
    /// stress-controlled walls get a half kick from the forces at t and drift. `forces` holds
    /// the particles' force on each wall at t.
    pub fn kick_drift(
        &mut self,
        walls: &mut [Wall],
        controls: &[WallControl],
        forces: &[Vec3],
        t: f64,
        dt: f64,
    ) {
        if !self.active {
            return;
        }
        for k in 0..walls.len() {
            match &controls[k] {
                WallControl::Fixed => {}
                WallControl::Prescribed(m) => {
                    let ts = t - self.stage_start;
                    self.displacement[k] = self.base[k] + m.displacement(ts + dt);
                    self.speed[k] = m.speed(ts + 0.5 * dt);
                }
                WallControl::Stress(c) => {
                    let a = self.acceleration(walls, k, c, &forces[k], t);
                    self.speed[k] += 0.5 * dt * a;
                    self.displacement[k] += dt * self.speed[k];
                }
            }
        }
        for (k, w) in walls.iter_mut().enumerate() {
            w.point = self.origin[k] + self.displacement[k] * w.normal;
            w.velocity = self.speed[k] * w.normal;
        }
    }

    /// Step 3: the second half kick of the stress-controlled walls, from the forces at t + Δt.
    pub fn kick(
        &mut self,
        walls: &mut [Wall],
        controls: &[WallControl],
        forces: &[Vec3],
        t_next: f64,
        dt: f64,
    ) {
        if !self.active {
            return;
        }
        for k in 0..walls.len() {
            if let WallControl::Stress(c) = &controls[k] {
                let a = self.acceleration(walls, k, c, &forces[k], t_next);
                self.speed[k] += 0.5 * dt * a;
                walls[k].velocity = self.speed[k] * walls[k].normal;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cosine_profile_starts_and_stops_smoothly() {
        let m = WallMotion::Cosine {
            displacement: 0.1,
            duration: 2.0,
        };
        assert_eq!(m.displacement(0.0), 0.0);
        assert!((m.displacement(1.0) - 0.05).abs() < 1e-15);
        assert!((m.displacement(2.0) - 0.1).abs() < 1e-15);
        assert!((m.displacement(5.0) - 0.1).abs() < 1e-15);
        assert_eq!(m.speed(0.0), 0.0);
        assert!(m.speed(2.0).abs() < 1e-15);
        // ṡ = s_f/2·ω·sin ωt, largest at T/2.
        let omega = std::f64::consts::PI / 2.0;
        assert!((m.speed(1.0) - 0.05 * omega).abs() < 1e-15);
        // The speed is the derivative of the displacement.
        let h = 1e-6;
        let fd = (m.displacement(0.7 + h) - m.displacement(0.7 - h)) / (2.0 * h);
        assert!((fd - m.speed(0.7)).abs() < 1e-9);
        let r = WallMotion::Ramp {
            velocity: -2.0,
            duration: 1.0,
        };
        assert_eq!(r.displacement(0.5), -1.0);
        assert_eq!(r.displacement(3.0), -2.0);
        assert_eq!(r.speed(3.0), 0.0);
    }

    /// The cyclic profile: continuous, at s_lo after each cycle, at s_lo + 2A at each half
    /// cycle, its speed the derivative of its displacement, at rest after the last cycle.
    #[test]
    fn cyclic_profile_swings_between_its_bounds() {
        for wave in [Wave::Cosine, Wave::Triangle] {
            let c = Cycles {
                low: 0.3,
                ramp: 1.0,
                amplitude: 0.05,
                period: 2.0,
                cycles: 3,
                wave,
            };
            let m = WallMotion::Cyclic(c);
            assert_eq!(c.end(), 7.0);
            assert_eq!(m.displacement(0.0), 0.0);
            assert_eq!(m.speed(0.0), 0.0);
            for k in 0..3 {
                let t0 = 1.0 + 2.0 * k as f64;
                assert!((m.displacement(t0) - 0.3).abs() < 1e-15, "{wave:?} {k}");
                assert!(
                    (m.displacement(t0 + 1.0) - 0.4).abs() < 1e-15,
                    "{wave:?} {k}"
                );
                assert!(
                    (m.displacement(t0 + 0.5) - 0.35).abs() < 1e-15,
                    "{wave:?} {k}"
                );
            }
            assert_eq!(m.displacement(9.0), 0.3);
            assert_eq!(m.speed(9.0), 0.0);
            let h = 1e-7;
            for t in [0.4, 1.3, 2.2, 3.9, 6.6] {
                let fd = (m.displacement(t + h) - m.displacement(t - h)) / (2.0 * h);
                assert!((fd - m.speed(t)).abs() < 1e-7, "{wave:?} at {t}: {fd}");
            }
        }
        // The cosine wave's speed peaks at A·2π/T a quarter into a cycle.
        let c = Cycles {
            low: 0.0,
            ramp: 0.0,
            amplitude: 1.0,
            period: 1.0,
            cycles: 1,
            wave: Wave::Cosine,
        };
        let v = WallMotion::Cyclic(c).speed(0.25);
        assert!((v - std::f64::consts::TAU).abs() < 1e-12);
    }

    #[test]
    fn area_is_the_product_of_spans() {
        let wall =
            |p: [f64; 3], n: [f64; 3]| Wall::new("w", Vec3::from(p), Vec3::from(n), 0).unwrap();
        let walls = [
            wall([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
            wall([0.0, 0.0, 3.0], [0.0, 0.0, -1.0]),
            wall([0.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
            wall([0.0, 2.0, 0.0], [0.0, -1.0, 0.0]),
        ];
        let area = WallArea::Spans {
            pairs: vec![[0, 1], [2, 3]],
            depth: 1.0,
        };
        assert_eq!(area.of(&walls), 6.0);
        assert_eq!(
            Pressure::Ramp {
                from: 1.0,
                to: 3.0,
                duration: 2.0
            }
            .at(1.0),
            2.0
        );
    }

    /// A free wall under a cyclic pressure, without damping, gains the momentum of its load,
    /// M·v(t) = A·∫p dt: the drive reads p at the kicks' times (velocity Verlet is the
    /// trapezoid rule of ∫p dt). After a whole number of cosine cycles ∫p dt is
    /// from·t + the ramp's low/2·T_r + (low + A)·N·T.
    #[test]
    fn free_wall_under_cyclic_pressure_gains_the_impulse_of_its_load() {
        let cycles = Cycles {
            low: 3.0,
            ramp: 0.5,
            amplitude: 1.0,
            period: 0.25,
            cycles: 4,
            wave: Wave::Cosine,
        };
        let pressure = Pressure::Cyclic { from: 2.0, cycles };
        assert_eq!(pressure.at(0.0), 2.0);
        assert!((pressure.at(0.5) - 5.0).abs() < 1e-15);
        assert!((pressure.at(0.625) - 7.0).abs() < 1e-15);
        assert!((pressure.at(1.5) - 5.0).abs() < 1e-12);
        let mut walls = [Wall::new("w", Vec3::zeros(), Vec3::z(), 0).unwrap()];
        let controls = [WallControl::Stress(StressControl {
            pressure,
            mass: 4.0,
            damping: 0.0,
            area: WallArea::Constant(3.0),
        })];
        let mut drive = WallDrive::new(&walls, &controls);
        let f = [Vec3::zeros()];
        let (dt, steps) = (1e-4, 15_000);
        for n in 0..steps {
            let t = n as f64 * dt;
            drive.kick_drift(&mut walls, &controls, &f, t, dt);
            drive.kick(&mut walls, &controls, &f, t + dt, dt);
        }
        let impulse = 2.0 * 1.5 + 0.5 * 3.0 * 0.5 + (3.0 + 1.0) * 4.0 * 0.25;
        let v = walls[0].velocity.z;
        assert!((v - 3.0 * impulse / 4.0).abs() < 1e-7 * v, "{v}");
    }

    /// A free stress-controlled wall with no particles accelerates at p·A/M: velocity Verlet is
    /// exact for a constant force.
    #[test]
    fn free_stress_wall_accelerates_at_p_a_over_m() {
        let mut walls = [Wall::new("w", Vec3::zeros(), Vec3::z(), 0).unwrap()];
        let controls = [WallControl::Stress(StressControl {
            pressure: Pressure::Constant(2.0),
            mass: 4.0,
            damping: 0.0,
            area: WallArea::Constant(3.0),
        })];
        let mut drive = WallDrive::new(&walls, &controls);
        let f = [Vec3::zeros()];
        let dt = 0.01;
        for n in 0..100 {
            let t = n as f64 * dt;
            drive.kick_drift(&mut walls, &controls, &f, t, dt);
            drive.kick(&mut walls, &controls, &f, t + dt, dt);
        }
        // a = 1.5, t = 1: s = 0.75, v = 1.5.
        assert!((walls[0].point.z - 0.75).abs() < 1e-12);
        assert!((walls[0].velocity.z - 1.5).abs() < 1e-12);
    }
}
