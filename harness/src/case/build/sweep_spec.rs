//! `[sweep]`: a dt sweep (`divisions` + `orders`), a bulk case's dt sweep (`divisions` with
//! `orders`, `limits`, `threads` or `skins`, and its `reference` and `nudges`), or a stability
//! sweep (`parameter` + `values` + `boundary`; in a bulk case with `dt_omega`, a stability map).

use super::{positive, CaseError};
use crate::case::schema::SweepSpec;
use crate::case::Case;

pub(super) fn check(case: &Case, sweep: &SweepSpec) -> Result<(), CaseError> {
    let path = &case.path;
    let bulk = crate::case::schema::macroscopic(case.file.case.kind);
    if let Some(m) = &bulk {
        let checked = !sweep.orders.is_empty()
            || !sweep.limits.is_empty()
            || !sweep.threads.is_empty()
            || !sweep.skins.is_empty();
        let given = checked || sweep.reference.is_some() || sweep.nudges.is_some();
        if sweep.divisions.is_empty() && given {
            return Err(CaseError::new(
                path,
                "sweep.divisions",
                "expected the n of Δt = t_c/n of the bulk dt sweep",
            ));
        }
        if !sweep.divisions.is_empty() && !checked {
            return Err(CaseError::new(
                path,
                "sweep",
                "expected `orders`, `limits`, `threads` or `skins` beside `divisions` (what the \
                 bulk sweep checks)",
            ));
        }
        let known = m.quantities();
        for (table, q, v) in sweep
            .orders
            .iter()
            .map(|(q, v)| ("orders", q, v))
            .chain(sweep.limits.iter().map(|(q, v)| ("limits", q, v)))
        {
            if !known.contains(q) {
                return Err(CaseError::new(
                    path,
                    format!("sweep.{table}.{q}"),
                    format!("expected one of {}", known.join(", ")),
                ));
            }
            positive(case, &format!("sweep.{table}.{q}"), *v, "value")?;
        }
        if let Some(n) = sweep.reference {
            positive(case, "sweep.reference", n, "n of Δt = t_c/n")?;
        }
        if sweep.nudges == Some(0) {
            return Err(CaseError::new(
                path,
                "sweep.nudges",
                "expected at least 1, got 0",
            ));
        }
        if let Some(k) = sweep.threads.iter().position(|t| *t == 0) {
            let field = format!("sweep.threads[{k}]");
            return Err(CaseError::new(
                path,
                field,
                "expected at least 1 thread, got 0",
            ));
        }
        if case.file.scene.periodic.is_some() && !sweep.skins.is_empty() {
            return Err(CaseError::new(
                path,
                "sweep.skins",
                "expected no skins in a periodic box: it wraps its positions at each list \
                 rebuild, whose steps the skin sets, so the skin moves the run's round-off",
            ));
        }
        for (k, s) in sweep.skins.iter().enumerate() {
            positive(
                case,
                &format!("sweep.skins[{k}]"),
                *s,
                "skin (× the largest radius)",
            )?;
        }
        if !sweep.dt_omega.is_empty() && sweep.parameter.is_none() {
            return Err(CaseError::new(
                path,
                "sweep.parameter",
                "expected the parameter of the stability map beside `dt_omega`",
            ));
        }
        for (k, d) in sweep.dt_omega.iter().enumerate() {
            positive(case, &format!("sweep.dt_omega[{k}]"), *d, "Δt·ω_max")?;
        }
    } else {
        for (field, given) in [
            ("dt_omega", !sweep.dt_omega.is_empty()),
            ("reference", sweep.reference.is_some()),
            ("nudges", sweep.nudges.is_some()),
            ("limits", !sweep.limits.is_empty()),
            ("threads", !sweep.threads.is_empty()),
            ("skins", !sweep.skins.is_empty()),
        ] {
            if given {
                return Err(CaseError::new(
                    path,
                    format!("sweep.{field}"),
                    "expected it only in a biaxial, cyclic, cooling, agglomeration or silo case (a bulk sweep)",
                ));
            }
        }
    }
    for (k, n) in sweep.divisions.iter().enumerate() {
        positive(
            case,
            &format!("sweep.divisions[{k}]"),
            *n,
            "n of Δt = t_c/n",
        )?;
    }
    if bulk.is_none() && sweep.divisions.is_empty() != sweep.orders.is_empty() {
        return Err(CaseError::new(
            path,
            "sweep",
            "expected `divisions` and `orders` together (a dt sweep), or neither",
        ));
    }
    for (q, order) in &sweep.orders {
        positive(
            case,
            &format!("sweep.orders.{q}"),
            *order,
            "convergence order",
        )?;
    }
    if sweep.parameter.is_some() != sweep.boundary.is_some() {
        return Err(CaseError::new(
            path,
            "sweep",
            "expected `parameter`, `values` and `boundary` together (a stability sweep)",
        ));
    }
    for (k, v) in sweep.values.iter().enumerate() {
        if !v.is_finite() {
            return Err(CaseError::new(
                path,
                format!("sweep.values[{k}]"),
                format!("expected a finite value, got {v}"),
            ));
        }
    }
    Ok(())
}
