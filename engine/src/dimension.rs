//! Two or three dimensions.
//!
//! In 2D the particles are discs in the x–z plane (z is "up", as in Luding's biaxial box): they
//! move in x and z and turn about y. Their mass and moment of inertia are per unit thickness,
//! m = ρ·π·r² and I = m·r²/2. The engine keeps 3-vectors and projects the total force onto the
//! plane and the torque onto the y axis, so round-off never lifts a disc out of its plane.

use crate::Vec3;

/// The dimension of a scene.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Dimension {
    /// Discs in the x–z plane.
    Two,
    /// Spheres.
    #[default]
    Three,
}

impl Dimension {
    /// The force with its out-of-plane component removed (2D), or unchanged (3D).
    #[inline(always)]
    pub fn project_force(self, f: Vec3) -> Vec3 {
        match self {
            Dimension::Two => Vec3::new(f.x, 0.0, f.z),
            Dimension::Three => f,
        }
    }

    /// The torque reduced to its component about the plane normal y (2D), or unchanged (3D).
    #[inline(always)]
    pub fn project_torque(self, t: Vec3) -> Vec3 {
        match self {
            Dimension::Two => Vec3::new(0.0, t.y, 0.0),
            Dimension::Three => t,
        }
    }

    /// The volume of a particle of radius r [m³]: a disc of unit thickness, π·r²·1 m, or a
    /// sphere, (4/3)·π·r³.
    #[inline(always)]
    pub fn particle_volume(self, r: f64) -> f64 {
        match self {
            Dimension::Two => std::f64::consts::PI * r * r,
            Dimension::Three => 4.0 / 3.0 * std::f64::consts::PI * r.powi(3),
        }
    }

    /// 2 or 3.
    pub fn count(self) -> usize {
        match self {
            Dimension::Two => 2,
            Dimension::Three => 3,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_dimensions_keep_the_xz_plane_and_the_y_rotation() {
        let v = Vec3::new(1.0, 2.0, 3.0);
        assert_eq!(Dimension::Two.project_force(v), Vec3::new(1.0, 0.0, 3.0));
        assert_eq!(Dimension::Two.project_torque(v), Vec3::new(0.0, 2.0, 0.0));
        assert_eq!(Dimension::Three.project_force(v), v);
        assert_eq!(Dimension::Three.project_torque(v), v);
    }
}
