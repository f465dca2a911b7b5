//! VTK output for ParaView (`--vtk`): particle snapshots as unstructured grids (`.vtu`, one vertex
//! per particle with radius, velocity, angular velocity, force, and the id and size of its cluster
//! of touching particles) and contact networks as poly
//! data (`.vtp`, one line per touching pair or particle–wall contact, with the normal force and
//! the force vector as cell data). `particles.pvd` and `contacts.pvd` collect the frames with
//! their times; they are rewritten after every frame, so a run that stops early leaves a
//! readable series. ASCII VTK XML, format version 0.1.
//!
//! In ParaView: open `particles.pvd`, apply the Glyph filter (sphere, scale by `radius`, factor 2)
//! and colour by `velocity` (or by `cluster_size` for an agglomerating gas); open `contacts.pvd` and colour or Tube-scale by `normal_force`.

use engine::observe::{Body, StepView};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Writes a frame every `every` steps.
pub struct VtkWriter {
    dir: PathBuf,
    every: u64,
    frames: Vec<(f64, String, String)>,
}

fn data_array(out: &mut String, name: &str, components: usize, values: impl Iterator<Item = f64>) {
    let _ = writeln!(
        out,
        "        <DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"{components}\" format=\"ascii\">"
    );
    let mut line = String::from("         ");
    for (k, v) in values.enumerate() {
        let _ = write!(line, " {v:e}");
        if (k + 1) % 12 == 0 {
            out.push_str(&line);
            out.push('\n');
            line = String::from("         ");
        }
    }
    out.push_str(&line);
    out.push_str("\n        </DataArray>\n");
}

fn int_array(out: &mut String, name: &str, values: impl Iterator<Item = usize>) {
    let _ = writeln!(
        out,
        "        <DataArray type=\"Int64\" Name=\"{name}\" format=\"ascii\">"
    );
    let text: Vec<String> = values.map(|v| v.to_string()).collect();
    for chunk in text.chunks(24) {
        let _ = writeln!(out, "          {}", chunk.join(" "));
    }
    out.push_str("        </DataArray>\n");
}

/// The `.vtu` text of the particles.
pub fn particles_vtu(view: &StepView<'_>) -> String {
    let s = view.state;
    let n = s.len();
    let mut out = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <UnstructuredGrid>\n",
    );
    let _ = writeln!(
        out,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">\n      <PointData Scalars=\"radius\" Vectors=\"velocity\">"
    );
    data_array(&mut out, "radius", 1, s.radius.iter().copied());
    let vec3 = |v: &[engine::Vec3]| v.iter().flat_map(|x| [x.x, x.y, x.z]).collect::<Vec<_>>();
    data_array(&mut out, "velocity", 3, vec3(&s.velocity).into_iter());
    data_array(
        &mut out,
        "angular_velocity",
        3,
        vec3(&s.angular_velocity).into_iter(),
    );
    data_array(&mut out, "force", 3, vec3(&s.force).into_iter());
    data_array(&mut out, "mass", 1, s.mass.iter().copied());
    // The clusters of touching particles: an id per cluster (its smallest particle index in
    // this frame) and its size.
    let (labels, _) = crate::measure::clusters::label(&s.position, &s.radius, view.periodic);
    let mut sizes = vec![0usize; n];
    for &l in &labels {
        sizes[l] += 1;
    }
    int_array(&mut out, "cluster", labels.iter().copied());
    int_array(&mut out, "cluster_size", labels.iter().map(|&l| sizes[l]));
    out.push_str("      </PointData>\n      <Points>\n");
    data_array(&mut out, "points", 3, vec3(&s.position).into_iter());
    out.push_str("      </Points>\n      <Cells>\n");
    int_array(&mut out, "connectivity", 0..n);
    int_array(&mut out, "offsets", 1..n + 1);
    let _ = writeln!(
        out,
        "        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">"
    );
    let ones: Vec<&str> = vec!["1"; n];
    for chunk in ones.chunks(48) {
        let _ = writeln!(out, "          {}", chunk.join(" "));
    }
    out.push_str(
        "        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n",
    );
    out
}

/// The `.vtp` text of the contact network: points are the particle centres followed by one
/// point per wall contact on the wall plane.
pub fn contacts_vtp(view: &StepView<'_>) -> String {
    let s = view.state;
    // Points 0..n are the particles by id, as in the `.vtu`.
    let mut points: Vec<engine::Vec3> = (0..s.len()).map(|k| s.position[view.index(k)]).collect();
    let mut lines: Vec<[usize; 2]> = Vec::new();
    let mut normal = Vec::new();
    let mut force = Vec::new();
    let id = |i: usize| s.id[i] as usize;
    for c in view.contacts() {
        let b = match c.b {
            Body::Particle(b) => id(b),
            Body::Wall(w) => {
                let n = view.walls[w].nearest(&s.position[c.a]).normal;
                points.push(s.position[c.a] + n * (s.radius[c.a] - c.overlap));
                points.len() - 1
            }
        };
        lines.push([id(c.a), b]);
        normal.push(c.normal_force);
        force.push(c.force_on_a);
    }
    let mut out = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <PolyData>\n",
    );
    let _ = writeln!(
        out,
        "    <Piece NumberOfPoints=\"{}\" NumberOfLines=\"{}\">\n      <CellData Scalars=\"normal_force\">",
        points.len(),
        lines.len()
    );
    data_array(&mut out, "normal_force", 1, normal.into_iter());
    data_array(
        &mut out,
        "force",
        3,
        force.iter().flat_map(|f| [f.x, f.y, f.z]),
    );
    out.push_str("      </CellData>\n      <Points>\n");
    data_array(
        &mut out,
        "points",
        3,
        points.iter().flat_map(|x| [x.x, x.y, x.z]),
    );
    out.push_str("      </Points>\n      <Lines>\n");
    int_array(&mut out, "connectivity", lines.iter().flatten().copied());
    int_array(&mut out, "offsets", (1..=lines.len()).map(|k| 2 * k));
    out.push_str("      </Lines>\n    </Piece>\n  </PolyData>\n</VTKFile>\n");
    out
}

fn collection(frames: &[(f64, String)]) -> String {
    let mut out = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n",
    );
    for (t, file) in frames {
        let _ = writeln!(
            out,
            "    <DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{file}\"/>"
        );
    }
    out + "  </Collection>\n</VTKFile>\n"
}

impl VtkWriter {
    pub fn new(dir: &Path, every: u64) -> Self {
        VtkWriter {
            dir: dir.to_path_buf(),
            every: every.max(1),
            frames: Vec::new(),
        }
    }

    /// The frames written so far (time [s], particles file, contacts file), for a checkpoint.
    pub fn frames(&self) -> &[(f64, String, String)] {
        &self.frames
    }

    /// Continues from a checkpoint's frames.
    pub fn resume(&mut self, frames: Vec<(f64, String, String)>) {
        self.frames = frames;
    }

    /// Writes a frame at step 0, every `every` steps and at the last step.
    pub fn observe(&mut self, view: &StepView<'_>) -> std::io::Result<()> {
        if !(view.step.is_multiple_of(self.every) || view.step == view.total_steps) {
            return Ok(());
        }
        std::fs::create_dir_all(&self.dir)?;
        let p = format!("particles_{:08}.vtu", view.step);
        let c = format!("contacts_{:08}.vtp", view.step);
        std::fs::write(self.dir.join(&p), particles_vtu(view))?;
        std::fs::write(self.dir.join(&c), contacts_vtp(view))?;
        self.frames.push((view.time, p, c));
        let parts: Vec<(f64, String)> = self.frames.iter().map(|f| (f.0, f.1.clone())).collect();
        let nets: Vec<(f64, String)> = self.frames.iter().map(|f| (f.0, f.2.clone())).collect();
        std::fs::write(self.dir.join("particles.pvd"), collection(&parts))?;
        std::fs::write(self.dir.join("contacts.pvd"), collection(&nets))?;
        Ok(())
    }
}
