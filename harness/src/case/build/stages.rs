//! The `[[stage]]`s of a staged case: each stage's step range and wall controls, and the
//! temperature and adhesion programs they make for the sintering law.
//!
//! - Stage k ends at T_k = duration_0 + … + duration_k and runs steps [s_k, s_{k+1}) with
//!   s_k = round(T_{k−1}/Δt) (s_0 = 0): the rounding does not accumulate; `[time] duration` must
//!   be the stages' total T (to 1e-9), and the run has round(T/Δt) steps.
//! - Its walls: the named ones take their control (a strain's profile runs over the stage, a
//!   pressure program restarts at its start); the others are fixed. The engine starts every
//!   profile from where the wall is ([`engine::wall::WallStage`]).
//! - Temperature: T_k at the stage's end, reached linearly over the stage from T_{k−1}
//!   (T_{−1} is `[contact.normal] temperature`, one row); held where a stage gives none. The
//!   program is the polyline through (0, T_{−1}) and every (t_end_k, T_k).
//! - Adhesion: a_k from the stage's start (a jump), kept where a stage gives none; a_{−1} = 1,
//!   and the first stage's a_0 holds from t = 0 on, so that the contacts form at it.

use super::walls;
use super::{non_negative, positive};
use crate::case::load::{Case, CaseError};
use crate::case::schema::{CaseKind, WallControlSpec};
use engine::contact::normal::sintering::{Program, MAX_ROWS};
use engine::contact::NormalModel;
use engine::dimension::Dimension;
use engine::wall::{Wall, WallControl, WallStage};

/// One stage of a built case.
#[derive(Clone, Debug, PartialEq)]
pub struct Stage {
    pub name: String,
    /// The steps before the stage starts, and the stage's own steps.
    pub start_step: u64,
    pub steps: u64,
    /// A vibration test: the axial wall's ring-down is measured.
    pub vibration: bool,
}

impl Stage {
    /// The index of the stage the state after `step` steps belongs to: the last one started
    /// before it (a stage's end state is its own).
    pub fn index_at(stages: &[Stage], step: u64) -> usize {
        stages
            .iter()
            .rposition(|s| s.start_step < step)
            .unwrap_or(0)
    }

    /// The stage's start and end times [s].
    pub fn span(&self, dt: f64) -> (f64, f64) {
        (
            self.start_step as f64 * dt,
            (self.start_step + self.steps) as f64 * dt,
        )
    }
}

/// The stages, the controls of the first one and the later changes, and the total steps.
pub(super) struct Stages {
    pub stages: Vec<Stage>,
    pub first: Vec<WallControl>,
    pub later: Vec<WallStage>,
    pub steps: u64,
}

/// Checks and builds the stages of a case (none for a case without `[[stage]]`).
pub(super) fn build(
    case: &Case,
    walls: &[Wall],
    dimension: Dimension,
) -> Result<Option<Stages>, CaseError> {
    let f = &case.file;
    let path = &case.path;
    let staged = f.case.kind == CaseKind::Staged;
    match (staged, f.stages.is_empty()) {
        (false, true) => return Ok(None),
        (false, false) => {
            return Err(CaseError::new(
                path,
                "stage",
                format!(
                    "only a kind = \"staged\" case has stages; this one is \"{}\"",
                    f.case.kind.as_str()
                ),
            ))
        }
        (true, true) => {
            return Err(CaseError::new(
                path,
                "stage",
                "missing: a staged case needs at least one [[stage]] with a name and a duration",
            ))
        }
        (true, false) => {}
    }
    for (k, w) in f.walls.iter().enumerate() {
        if w.control != WallControlSpec::Fixed {
            return Err(CaseError::new(
                path,
                format!("wall[{k}].control"),
                "a staged case sets the wall controls per stage, in [[stage]] walls = { ... }",
            ));
        }
    }
    let dt = f.time.dt;
    // The axial wall: the upper z wall (normal −z), as the measures take it.
    let top = walls
        .iter()
        .position(|w| w.is_plane() && w.axis() == Some(2) && w.normal.z < 0.0)
        .unwrap_or(usize::MAX);
    let mut stages = Vec::new();
    let mut controls = Vec::new();
    let mut start = 0u64;
    let mut end_time = 0.0;
    for (k, s) in f.stages.iter().enumerate() {
        let field = |name: &str| format!("stage[{k}].{name}");
        if s.name.trim().is_empty() || stages.iter().any(|o: &Stage| o.name == s.name) {
            return Err(CaseError::new(
                path,
                field("name"),
                format!("expected a name of its own, got `{}`", s.name),
            ));
        }
        let Some(duration) = s.duration else {
            return Err(CaseError::new(
                path,
                field("duration"),
                "missing: expected the stage's simulated time in s",
            ));
        };
        positive(case, &field("duration"), duration, "duration in s")?;
        end_time += duration;
        let end = (end_time / dt).round();
        let steps = end - start as f64;
        if steps < 1.0 || end > u64::MAX as f64 / 4.0 {
            return Err(CaseError::new(
                path,
                field("duration"),
                format!("expected at least one time step of {dt:e} s, got {duration:e} s"),
            ));
        }
        let steps = steps as u64;
        let mut stage_controls = vec![WallControl::Fixed; walls.len()];
        for (name, spec) in &s.walls {
            let Some(w) = walls.iter().position(|w| &w.name == name) else {
                let names: Vec<&str> = walls.iter().map(|w| w.name.as_str()).collect();
                return Err(CaseError::new(
                    path,
                    field(&format!("walls.{name}")),
                    format!("no wall of that name; the walls are {}", names.join(", ")),
                ));
            };
            stage_controls[w] = walls::control(
                case,
                walls,
                dimension,
                w,
                spec,
                field(&format!("walls.{name}")),
                duration,
            )?;
        }
        if let Some(t) = s.temperature {
            positive(case, &field("temperature"), t, "temperature in K")?;
        }
        if let Some(a) = s.adhesion {
            non_negative(case, &field("adhesion"), a, "kc factor")?;
        }
        if s.vibration && !matches!(stage_controls.get(top), Some(WallControl::Stress(_))) {
            return Err(CaseError::new(
                path,
                field("vibration"),
                "a vibration test needs the top wall stress-controlled in its stage \
                 (walls.top = { mode = \"stress\", ... })",
            ));
        }
        stages.push(Stage {
            name: s.name.clone(),
            start_step: start,
            steps,
            vibration: s.vibration,
        });
        controls.push(stage_controls);
        start += steps;
    }
    if (f.time.duration - end_time).abs() > 1e-9 * end_time {
        return Err(CaseError::new(
            path,
            "time.duration",
            format!(
                "expected the stages' total, {end_time} s ({start} steps of {dt:e} s), got {} s",
                f.time.duration
            ),
        ));
    }
    let mut controls = controls.into_iter();
    let first = controls.next().unwrap_or_default();
    let later = stages
        .iter()
        .skip(1)
        .zip(controls)
        .map(|(s, c)| WallStage {
            start_step: s.start_step,
            controls: c,
        })
        .collect();
    Ok(Some(Stages {
        stages,
        first,
        later,
        steps: start,
    }))
}

/// Writes the stages' temperatures and adhesion factors into the sintering law's programs.
pub(super) fn apply_programs(
    case: &Case,
    stages: &[Stage],
    normal: &mut NormalModel,
) -> Result<(), CaseError> {
    let f = &case.file;
    let path = &case.path;
    let dt = f.time.dt;
    let uses = |pick: fn(&crate::case::schema::StageSpec) -> bool| f.stages.iter().position(pick);
    let temperature = uses(|s| s.temperature.is_some());
    let adhesion = uses(|s| s.adhesion.is_some());
    let NormalModel::Sintering(p) = normal else {
        if let Some(k) = temperature.or(adhesion) {
            let what = if temperature == Some(k) {
                "temperature"
            } else {
                "adhesion"
            };
            return Err(CaseError::new(
                path,
                format!("stage[{k}].{what}"),
                "a stage's temperature or adhesion needs [contact.normal] model = \"sintering\"",
            ));
        }
        return Ok(());
    };
    let too_many = |field: String, n: usize| {
        CaseError::new(
            path,
            field,
            format!("the stages make a program of {n} points; the law takes at most {MAX_ROWS}"),
        )
    };
    if let Some(k) = temperature {
        let rows = p.temperature.points();
        if rows.len() != 1 {
            return Err(CaseError::new(
                path,
                "contact.normal.temperature",
                format!(
                    "the stages set the temperature program (stage[{k}].temperature); give the \
                     starting temperature alone, [[0.0, T0]], got {} rows",
                    rows.len()
                ),
            ));
        }
        let mut points = vec![[0.0, rows[0][1]]];
        let mut current = rows[0][1];
        for (s, spec) in stages.iter().zip(&f.stages) {
            current = spec.temperature.unwrap_or(current);
            points.push([s.span(dt).1, current]);
        }
        let n = points.len();
        p.temperature =
            Program::new(&points).map_err(|_| too_many(format!("stage[{k}].temperature"), n))?;
    }
    if let Some(k) = adhesion {
        if p.adhesion.is_some() {
            return Err(CaseError::new(
                path,
                "contact.normal.adhesion",
                format!(
                    "the stages set the adhesion program (stage[{k}].adhesion); remove this one"
                ),
            ));
        }
        // The first stage's factor holds from the start (contacts form at it); a later one jumps.
        let mut current = f.stages[0].adhesion.unwrap_or(1.0);
        let mut points = vec![[0.0, current]];
        for (s, spec) in stages.iter().zip(&f.stages).skip(1) {
            if let Some(a) = spec.adhesion.filter(|a| *a != current) {
                let t = s.span(dt).0;
                points.push([t, current]);
                points.push([t, a]);
                current = a;
            }
        }
        let n = points.len();
        p.adhesion =
            Some(Program::new(&points).map_err(|_| too_many(format!("stage[{k}].adhesion"), n))?);
    }
    Ok(())
}
