//! Neighbour search: a cell list feeds a Verlet list of candidate pairs.
//!
//! The Verlet list holds every pair closer than r_i + r_j + skin. It is rebuilt only when some
//! particle has moved more than skin/2 since the last build, which guarantees that no contact is
//! missed in between. There is never an O(N²) pair loop.

pub mod cell_list;
pub mod verlet_list;

pub use cell_list::CellList;
pub use verlet_list::NeighborList;
