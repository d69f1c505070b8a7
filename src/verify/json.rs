//! The verification as a JSON summary (`summary.json` beside the report): the counts per
//! outcome, whether the exit status is success, and per case its models, verdict, worst check
//! and every check (value, unit, limits, goal with grounds, margins, outcome). Non-finite
//! numbers are `null`.

use super::{scorecard, CaseResult, Check, Summary};
use serde_json::{json, Map, Value};
use std::path::{Path, PathBuf};

fn check_json(c: &Check) -> Value {
    let (mc, mg) = scorecard::margins(c);
    json!({
        "quantity": c.quantity,
        "max_error": c.max_error,
        "unit": c.unit,
        "criterion": c.criterion,
        "goal": c.goal.map(|g| json!({
            "value": g.value,
            "label": g.label,
            "rationale": g.rationale,
        })),
        "margin_criterion": mc,
        "margin_goal": mg,
        "outcome": c.outcome().label(),
        "known_issue": c.known_issue,
        "note": c.note,
    })
}

/// The summary as a JSON value. `header` is the line about the run.
pub fn summary(results: &[CaseResult], header: &str) -> Value {
    // Counts keyed by the outcome labels the checks carry (whatever kinds there are).
    let mut counts = Map::new();
    for c in results.iter().flat_map(|r| &r.checks) {
        let n = counts
            .entry(c.outcome().label())
            .or_insert_with(|| Value::from(0u64));
        *n = Value::from(n.as_u64().unwrap_or(0) + 1);
    }
    let not_run = results.iter().filter(|r| r.not_run.is_some()).count();
    let cases: Vec<Value> = results
        .iter()
        .map(|r| {
            json!({
                "case": r.case,
                "description": r.description,
                "models": scenario_models(&r.case),
                "verdict": scorecard::verdict(r),
                "not_run": r.not_run,
                "seconds": r.seconds,
                "worst_check": scorecard::worst_check(r).map(|c| c.quantity.clone()),
                "checks": r.checks.iter().map(check_json).collect::<Vec<_>>(),
            })
        })
        .collect();
    json!({
        "header": header,
        "exit_ok": Summary::of(results).ok(),
        "counts": counts,
        "not_run": not_run,
        "cases": cases,
    })
}

fn scenario_models(id: &str) -> Option<String> {
    crate::sim::scenario::case(id)
        .ok()
        .map(|sc| scorecard::models_on(&sc))
}

/// Writes `dir/summary.json`; returns its path.
pub fn write(results: &[CaseResult], header: &str, dir: &Path) -> std::io::Result<PathBuf> {
    let text =
        serde_json::to_string_pretty(&summary(results, header)).map_err(std::io::Error::other)?;
    super::report::write_atomically(dir, "summary.json", &(text + "\n"))
}

#[cfg(test)]
mod tests {
    use super::super::Goal;
    use super::*;

    #[test]
    fn summary_has_counts_cases_and_checks_with_margins() {
        let mut a = Check::new("2", "J2000 position vs Kepler", 5e-6, "m");
        a.with_criterion(Some(1e-3)).with_goal(Some(Goal {
            value: 1e-5,
            label: "RK4 floor",
            rationale: "why",
        }));
        let b = Check::new("2", "energy drift", f64::NAN, "");
        let results = vec![CaseResult {
            case: "2".into(),
            checks: vec![a, b],
            ..Default::default()
        }];
        let text = serde_json::to_string(&summary(&results, "h")).unwrap();
        let v: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["counts"]["pass"], 1);
        assert_eq!(v["counts"]["FAIL"], 1, "NaN fails");
        assert_eq!(v["exit_ok"], false);
        let c = &v["cases"][0];
        assert_eq!(c["models"], "point-mass gravity");
        assert_eq!(c["verdict"], "FAIL");
        assert_eq!(c["worst_check"], "energy drift");
        assert_eq!(c["checks"][0]["margin_criterion"], 5e-3);
        assert_eq!(c["checks"][0]["margin_goal"], 0.5);
        assert_eq!(c["checks"][0]["goal"]["label"], "RK4 floor");
        assert_eq!(c["checks"][1]["max_error"], Value::Null);
    }
}
