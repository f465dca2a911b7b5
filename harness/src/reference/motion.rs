//! Closed forms for a sphere on a plane wall with Coulomb friction and rolling and torsion
//! resistance (rigid-body mechanics of a solid sphere, I = (2/5)·m·r²). The formulas below are
//! for the sphere; for a disc (2D, I = (1/2)·m·r²) the same derivation with β = I/(m·r²) in place
//! of 2/5 gives t* = v0/(μ_d·g_n·(1 + 1/β)), v = v0/(1 + β), a = g_t/(1 + β) on an incline up to
//! g_t/g_n = μ_s·(1 + β)/β, sliding α = μ_d·g_n/(β·r), and a rolling-resistance deceleration
//! μ_r·g_n·(a/r)/(1 + β): a disc ends at 2/3 of v0 instead of 5/7.
//!
//! With g_n the component of gravity into the wall and g_t its component along it:
//! - **sliding to rolling** (thrown at v0 without spin): the contact slides, so friction μ_d·m·g_n
//!   decelerates at μ_d·g_n and spins the sphere up at (5/2)·μ_d·g_n/r, until v = r·ω at
//!   t* = 2·v0/(7·μ_d·g_n), after which it rolls at 5·v0/7;
//! - **incline** (released at rest): rolling without slip needs a friction force (2/7)·m·g_t, so
//!   the sphere rolls at a = (5/7)·g_t, α = a/r while g_t/g_n ≤ (7/2)·μ_s; otherwise it slides
//!   at a = g_t − μ_d·g_n with α = (5/2)·μ_d·g_n/r;
//! - **rolling resistance** (rolling at v0 = r·ω0): the torque a·μ_r·m·g_n, with a = R* = r for a
//!   wall, slows the rolling sphere (friction keeps v = r·ω) at (5/7)·μ_r·g_n·a/r;
//! - **torsion resistance** (spinning at ω0 about the normal): the torque a·μ_o·m·g_n slows the
//!   spin at (5/2)·μ_o·g_n·a/r².

use super::Reference;
use crate::case::load::Case;
use crate::case::schema::{MeshSpec, MotionKind, WallShapeKind};
use engine::Vec3;

fn reference(quantity: &str, value: f64, source: &str) -> Reference {
    Reference {
        quantity: quantity.into(),
        value,
        source: source.into(),
    }
}

/// A flat mesh floor's normal: its file's first triangle's, turned towards the sphere at `x`
/// (in the file's units scaled and shifted as the case says).
fn mesh_normal(case: &Case, m: &MeshSpec, x: Vec3) -> Result<Vec3, String> {
    let path = crate::case::build::mesh_path(case, &m.file);
    let t = crate::case::build::read_stl(&path)?;
    let scale = m.scale.unwrap_or(1.0);
    let shift = m.translate.map_or(Vec3::zeros(), Vec3::from);
    let c = t
        .first()
        .ok_or("the mesh has no triangles")?
        .map(|c| c * scale + shift);
    Ok(crate::case::build::facing_normal(&c, &x))
}

/// The references of a motion case.
pub fn references(case: &Case) -> Result<Vec<Reference>, String> {
    let file = &case.file;
    let kind = file
        .motion
        .as_ref()
        .ok_or("a motion case needs [motion]")?
        .expect;
    let (p, n) = match (
        file.particles.as_slice(),
        file.walls.as_slice(),
        file.meshes.as_slice(),
    ) {
        ([p], [w], []) if w.shape == WallShapeKind::Plane => {
            (p, super::wall_normal(w, Vec3::from(p.position))?)
        }
        ([p], [], [m]) => (p, mesh_normal(case, m, Vec3::from(p.position))?),
        _ => {
            return Err("a motion case needs one particle and one wall (a plane or a mesh)".into())
        }
    };
    let g = Vec3::from(file.scene.gravity);
    let g_n = -g.dot(&n);
    if !(g_n > 0.0) {
        return Err("gravity must press the sphere onto the wall".into());
    }
    let g_t = (g + g_n * n).norm();
    let r = p.radius;
    let a = r; // R* against a wall.
               // β = I/(m r²): solid sphere or disc.
    let beta = if file.scene.dimension == 2 { 0.5 } else { 0.4 };
    let shape = if file.scene.dimension == 2 {
        "disc"
    } else {
        "sphere"
    };
    let v0 = Vec3::from(p.velocity);
    let v0_t = (v0 - v0.dot(&n) * n).norm();
    let tangential = file.contact.sliding();
    let need = |what: &str| format!("a {what} motion needs [contact.{what}]");
    let mut refs = Vec::new();
    match kind {
        MotionKind::SlidingToRolling => {
            let mu = tangential.ok_or(need("tangential"))?.mu_dynamic();
            let src = &format!(
                "rigid {shape} sliding then rolling (β = I/mr² = {beta}): a = μ_d·g_n, \
                 t* = v0/(μ_d·g_n·(1 + 1/β)), v = v0/(1 + β)"
            );
            refs.push(reference("slip_deceleration", mu * g_n, src));
            refs.push(reference(
                "slip_duration",
                v0_t / (mu * g_n * (1.0 + 1.0 / beta)),
                src,
            ));
            refs.push(reference("rolling_speed", v0_t / (1.0 + beta), src));
        }
        MotionKind::Incline => {
            let spring = tangential.ok_or(need("tangential"))?;
            let limit = (1.0 + beta) / beta;
            if g_t / g_n <= limit * spring.mu_static {
                let src = &format!(
                    "{shape} rolling without slip down an incline (tanθ ≤ {limit}μ_s): \
                     a = g_t/(1 + β), β = {beta}"
                );
                refs.push(reference("acceleration", g_t / (1.0 + beta), src));
                refs.push(reference(
                    "angular_acceleration",
                    g_t / ((1.0 + beta) * r),
                    src,
                ));
            } else {
                let mu = spring.mu_dynamic();
                let src = &format!(
                    "{shape} sliding down an incline (tanθ > {limit}μ_s): a = g_t − μ_d·g_n, \
                     α = μ_d·g_n/(β·r)"
                );
                refs.push(reference("acceleration", g_t - mu * g_n, src));
                refs.push(reference(
                    "angular_acceleration",
                    mu * g_n / (beta * r),
                    src,
                ));
            }
        }
        MotionKind::RollingResistance => {
            let mu = file
                .contact
                .rolling
                .as_ref()
                .ok_or(need("rolling"))?
                .mu_dynamic();
            let src = &format!(
                "rolling {shape} slowed by the rolling torque a·μ_r·m·g_n: μ_r·g_n·(a/r)/(1 + β)"
            );
            refs.push(reference(
                "deceleration",
                mu * g_n * a / (r * (1.0 + beta)),
                src,
            ));
        }
        MotionKind::TorsionResistance => {
            let mu = file
                .contact
                .torsion
                .as_ref()
                .ok_or(need("torsion"))?
                .mu_dynamic();
            if file.scene.dimension == 2 {
                return Err("a disc in the x–z plane cannot spin about the wall normal".into());
            }
            let src = "spin about the normal slowed by the torque a·μ_o·m·g_n: (5/2)·μ_o·g_n·a/r²";
            refs.push(reference(
                "angular_deceleration",
                mu * g_n * a / (beta * r * r),
                src,
            ));
        }
    }
    Ok(refs)
}
