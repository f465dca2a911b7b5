//! What the engine records in a biaxial case beyond the shared columns: the contact stress
//! tensor, energies, particle rotations, the coordination number and fabric, and packing snapshots at
//! chosen axial strains for the report's pictures.
//!
//! A staged case adds the stage, the solid fraction, the temperature and the contacts' mean
//! (k1, k̂2, kc) to every row ([`crate::measure::staged::STAGED_COLUMNS`]), and snapshots the
//! packing at the end of every stage.
//!
//! The engine keeps no orientation, so the recorder integrates each particle's rotation about
//! the out-of-plane axis y itself, θ_i += ω_i,y·Δt after every step (exact for the discs of 2D,
//! the in-plane rotation for a plane-strain 3D box).

use crate::case::build::Stage;
use crate::measure::biaxial::BiaxialBox;
use engine::contact::NormalModel;
use engine::observe::{stress, Body, StepView};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// One packing snapshot: what the report draws.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct Snapshot {
    pub axial_strain: f64,
    pub time: f64,
    pub dimension: u8,
    /// The box: x and z extents [m] (lower corner, upper corner).
    pub box_min: [f64; 2],
    pub box_max: [f64; 2],
    /// [x, z, r, θ_y (rad), fluctuating kinetic energy ½m|v − v_affine|² (J)] per particle,
    /// v_affine the homogeneous deformation of the box at the walls' velocities.
    pub particles: Vec<[f64; 5]>,
    /// [x_a, z_a, x_b, z_b, f_n (N)] per contact with f_n > 0: centre to centre, or centre to
    /// the wall plane.
    pub contacts: Vec<[f64; 5]>,
    /// kc (N/m) of each contact above, where the law changes it in time (sintering, healing):
    /// the particle–particle contacts have it, wall contacts `None`. Empty for other laws.
    #[serde(default)]
    pub contact_stiffness: Vec<Option<f64>>,
}

/// What a staged case records beyond a biaxial one.
pub struct StagedExtras {
    pub stages: Vec<Stage>,
    /// Σ particle volumes [m³] (areas in 2D).
    pub solid: f64,
    pub law: NormalModel,
}

impl StagedExtras {
    /// The law's (k1, k̂2, kc) where they are constants; zero for a law without them.
    fn constant_stiffness(&self) -> [f64; 3] {
        match &self.law {
            NormalModel::Luding(p) => [p.k1, p.k2_max, p.kc],
            _ => [0.0; 3],
        }
    }

    fn temperature(&self, t: f64) -> f64 {
        match &self.law {
            NormalModel::Sintering(p) => p.temperature.at(t),
            _ => 0.0,
        }
    }
}

/// What a biaxial recording has gathered so far, for a checkpoint.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct BiaxialProgress {
    spans0: [f64; 3],
    rotation: Vec<f64>,
    pending: Vec<f64>,
    written: Vec<PathBuf>,
}

/// The per-run state of a biaxial recording.
pub struct BiaxialRecorder {
    pub geometry: BiaxialBox,
    spans0: [f64; 3],
    rotation: Vec<f64>,
    /// Axial strains still to snapshot, ascending.
    pending: Vec<f64>,
    dir: PathBuf,
    pub written: Vec<PathBuf>,
    pub staged: Option<StagedExtras>,
}

impl BiaxialRecorder {
    pub fn new(geometry: BiaxialBox, snapshots: &[f64], dir: &Path) -> Self {
        let mut pending = snapshots.to_vec();
        pending.sort_by(f64::total_cmp);
        BiaxialRecorder {
            geometry,
            spans0: [1.0; 3],
            rotation: Vec::new(),
            pending,
            dir: dir.join("snapshots"),
            written: Vec::new(),
            staged: None,
        }
    }

    /// A recorder for a staged case: no strain snapshots, one at the end of every stage.
    pub fn staged(geometry: BiaxialBox, extras: StagedExtras, dir: &Path) -> Self {
        let mut r = BiaxialRecorder::new(geometry, &[], dir);
        r.staged = Some(extras);
        r
    }

    /// What it has gathered, for a checkpoint.
    pub fn progress(&self) -> BiaxialProgress {
        BiaxialProgress {
            spans0: self.spans0,
            rotation: self.rotation.clone(),
            pending: self.pending.clone(),
            written: self.written.clone(),
        }
    }

    /// Continues from a checkpoint's progress.
    pub fn resume(&mut self, p: BiaxialProgress) {
        (self.spans0, self.rotation) = (p.spans0, p.rotation);
        (self.pending, self.written) = (p.pending, p.written);
    }

    /// Called after every step: integrates the rotations, and writes a snapshot when the axial
    /// strain passes the next chosen value.
    pub fn observe(&mut self, view: &StepView<'_>) -> std::io::Result<()> {
        let s = view.state;
        if view.step == 0 {
            self.spans0 = self.geometry.spans(view.walls);
            self.rotation = vec![0.0; s.len()];
        } else {
            // By particle id: the engine may sort the particles in space.
            for (id, w) in s.id.iter().zip(&s.angular_velocity) {
                self.rotation[*id as usize] += w.y * view.dt;
            }
        }
        let spans = self.geometry.spans(view.walls);
        let a = self.geometry.axial_axis;
        let strain = (self.spans0[a] - spans[a]) / self.spans0[a];
        if let Some(extras) = &self.staged {
            let end = extras
                .stages
                .iter()
                .enumerate()
                .find(|(_, s)| s.start_step + s.steps == view.step);
            if let Some((k, s)) = end {
                let snap = self.snapshot(view, strain);
                std::fs::create_dir_all(&self.dir)?;
                let path = self.dir.join(format!("stage-{k}-{}.json", s.name));
                std::fs::write(&path, serde_json::to_string(&snap)? + "\n")?;
                self.written.push(path);
            }
        }
        while let Some(&next) = self.pending.first() {
            if strain + 1e-12 < next {
                break;
            }
            self.pending.remove(0);
            let snap = self.snapshot(view, strain);
            std::fs::create_dir_all(&self.dir)?;
            let path = self.dir.join(format!("strain-{next:.3}.json"));
            std::fs::write(&path, serde_json::to_string(&snap)? + "\n")?;
            self.written.push(path);
        }
        Ok(())
    }

    /// A full row: the shared columns and the engine's further ones.
    pub fn row(&self, view: &StepView<'_>) -> Vec<f64> {
        let mut row = self
            .geometry
            .row(view.time, view.walls, view.wall_forces, &self.spans0);
        row.extend(self.extra_columns(view));
        if let Some(extras) = &self.staged {
            let stage = Stage::index_at(&extras.stages, view.step);
            let spans = self.geometry.spans(view.walls);
            let volume: f64 = spans.iter().product();
            let (mut sum, mut n) = ([0.0; 3], 0usize);
            for (k, _) in view.interacting_pairs() {
                if let Some(s) = (view.contact_stiffness)(k) {
                    (0..3).for_each(|i| sum[i] += s[i]);
                    n += 1;
                }
            }
            let mean = if n > 0 {
                sum.map(|s| s / n as f64)
            } else {
                extras.constant_stiffness()
            };
            row.extend([
                stage as f64,
                extras.solid / volume,
                extras.temperature(view.time),
            ]);
            row.extend(mean);
        }
        row
    }

    /// The engine's further columns (see [`crate::measure::biaxial::ENGINE_COLUMNS`]).
    pub fn extra_columns(&self, view: &StepView<'_>) -> Vec<f64> {
        let spans = self.geometry.spans(view.walls);
        let volume: f64 = spans.iter().product();
        let sigma = stress::contact_stress(view, volume);
        let s = view.state;
        let n = s.len().max(1) as f64;
        let mean = self.rotation.iter().sum::<f64>() / n;
        let mean_abs = self.rotation.iter().map(|t| t.abs()).sum::<f64>() / n;
        let g = &self.geometry;
        let fabric = crate::measure::fabric::row(&stress::fabric(view), g.axial_axis, g.two_d);
        let mut row = vec![
            sigma[(0, 0)],
            sigma[(1, 1)],
            sigma[(2, 2)],
            0.5 * (sigma[(0, 2)] + sigma[(2, 0)]),
            s.translational_energy(),
            s.rotational_energy(),
            (view.elastic_energy)(),
            mean,
            mean_abs,
            stress::coordination(view),
        ];
        row.extend(fabric);
        row
    }

    fn snapshot(&self, view: &StepView<'_>, strain: f64) -> Snapshot {
        let s = view.state;
        let x = &s.position;
        let pairs = self.geometry.pairs;
        let affine = |p: &engine::Vec3| {
            let mut v = engine::Vec3::zeros();
            for (a, pair) in pairs.iter().enumerate() {
                if let Some([lo, hi]) = pair {
                    let (wl, wh) = (&view.walls[*lo], &view.walls[*hi]);
                    let f = (p[a] - wl.point[a]) / (wh.point[a] - wl.point[a]);
                    v[a] = wl.velocity[a] + f * (wh.velocity[a] - wl.velocity[a]);
                }
            }
            v
        };
        let particles = (0..s.len())
            .map(|k| {
                let i = view.index(k);
                [
                    x[i].x,
                    x[i].z,
                    s.radius[i],
                    self.rotation.get(k).copied().unwrap_or(0.0),
                    0.5 * s.mass[i] * (s.velocity[i] - affine(&x[i])).norm_squared(),
                ]
            })
            .collect();
        let contact_stiffness = if self.staged.is_some() {
            let pairs = view
                .interacting_pairs()
                .filter(|(_, r)| r.normal_force > 0.0)
                .map(|(k, _)| (view.contact_stiffness)(k).map(|s| s[2]));
            let walls = view
                .contacts()
                .filter(|c| matches!(c.b, Body::Wall(_)) && c.normal_force > 0.0)
                .map(|_| None);
            let all: Vec<Option<f64>> = pairs.chain(walls).collect();
            if all.iter().any(Option::is_some) {
                all
            } else {
                Vec::new()
            }
        } else {
            Vec::new()
        };
        let contacts = view
            .contacts()
            .filter(|c| c.normal_force > 0.0)
            .map(|c| {
                let a = x[c.a];
                let b = match c.b {
                    Body::Particle(b) => x[b],
                    Body::Wall(w) => a - view.walls[w].normal * (s.radius[c.a] - c.overlap),
                };
                [a.x, a.z, b.x, b.z, c.normal_force]
            })
            .collect();
        let bound = |axis: usize, k: usize| {
            self.geometry.pairs[axis].map_or(0.0, |p| view.walls[p[k]].point[axis])
        };
        Snapshot {
            axial_strain: strain,
            time: view.time,
            dimension: if self.geometry.two_d { 2 } else { 3 },
            box_min: [bound(0, 0), bound(2, 0)],
            box_max: [bound(0, 1), bound(2, 1)],
            particles,
            contacts,
            contact_stiffness,
        }
    }
}
