//! Time integration, chosen once per run: velocity Verlet (the default, as LIGGGHTS and LAMMPS),
//! symplectic Euler (one pass, first order) and Gear's predictor–corrector (higher order for
//! smooth forces).

pub mod gear;
pub mod symplectic_euler;
pub mod verlet;

/// The integrators a scene can select.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum IntegratorKind {
    #[default]
    VelocityVerlet,
    SymplecticEuler,
    Gear,
}
