//! The run's checkpoint options, which the engine backend reads from the built case.

/// When the engine run writes `engine/checkpoint.bin`, and whether it continues from one.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Checkpoints {
    /// Every this many steps (and on a signal, always).
    pub every: Option<u64>,
    /// Continue from the checkpoint in the output folder.
    pub resume: bool,
    /// The `--nudge` of the run: a checkpoint continues only the run that wrote it.
    pub nudge: Option<usize>,
}
