//! The criteria table as text: one line per check, the counts, and how they set the exit
//! status.

use super::{CaseResult, Goal, Outcome};

/// Counts of a verification.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Summary {
    pub pass: usize,
    pub fail: usize,
    /// Failed checks marked as known reference-data discrepancies (not in `fail`).
    pub known_fail: usize,
    pub info: usize,
    pub not_run: usize,
}

impl Summary {
    pub fn of(results: &[CaseResult]) -> Self {
        let mut s = Summary::default();
        for r in results {
            s.not_run += usize::from(r.not_run.is_some());
            for c in &r.checks {
                match c.outcome() {
                    Outcome::Pass => s.pass += 1,
                    Outcome::Fail => s.fail += 1,
                    Outcome::KnownFail => s.known_fail += 1,
                    Outcome::Info => s.info += 1,
                }
            }
        }
        s
    }

    /// Whether the exit status is success: no failed check except known reference-data
    /// discrepancies, and every case ran.
    pub fn ok(&self) -> bool {
        self.fail == 0 && self.not_run == 0
    }
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or("-".into(), |v| format!("{v:.1e}"))
}

const GOAL_HEADER: &str = "goal (grounds)";

/// A goal as the table prints it: the value (right-aligned in 7 characters) and the short
/// label of its grounds; the full rationale is in the HTML report.
pub fn goal_text(goal: Option<Goal>) -> String {
    match goal {
        None => format!("{:>7}", "-"),
        Some(g) => format!("{:>7} ({})", format!("{:.1e}", g.value), g.label),
    }
}

/// The criteria table as text (one line per check; not-run cases one line each) with a
/// footer explaining the exit status.
pub fn format_table(results: &[CaseResult]) -> String {
    let w = results
        .iter()
        .map(|r| r.case.len())
        .max()
        .unwrap_or(0)
        .max(10);
    let gw = results
        .iter()
        .flat_map(|r| &r.checks)
        .map(|c| goal_text(c.goal).chars().count())
        .max()
        .unwrap_or(0)
        .max(GOAL_HEADER.len());
    let mut s = format!(
        "{:<w$} {:<50} {:>11} {:<6} {:>9} {:<gw$}  {:<6} note\n",
        "case", "quantity", "max error", "unit", "criterion", GOAL_HEADER, "result"
    );
    for r in results {
        if let Some(why) = &r.not_run {
            s += &format!("{:<w$} NOT RUN: {why}\n", r.case);
            continue;
        }
        if r.checks.is_empty() {
            s += &format!("{:<w$} ran; no reference for this case\n", r.case);
        }
        for c in &r.checks {
            let o = c.outcome();
            let note = match (c.known_issue, &c.note) {
                (Some(k), _) if o == Outcome::KnownFail => format!("known: {k}"),
                (Some(k), Some(n)) => format!("{n}; {k}"),
                (Some(k), None) => k.to_string(),
                (None, Some(n)) => n.clone(),
                (None, None) => String::new(),
            };
            s += &format!(
                "{:<w$} {:<50} {:>11.3e} {:<6} {:>9} {:<gw$}  {:<6} {}\n",
                c.case,
                c.quantity,
                c.max_error,
                c.unit,
                fmt_opt(c.criterion),
                goal_text(c.goal),
                o.label(),
                note
            );
        }
    }
    s += &footer(&Summary::of(results));
    s
}

/// The table footer: counts and how they set the exit status.
pub fn footer(sm: &Summary) -> String {
    let mut s = format!(
        "\n{} pass, {} FAIL, {} FAIL* (known reference-data discrepancy), {} info (no criterion), {} case(s) not run.\n",
        sm.pass, sm.fail, sm.known_fail, sm.info, sm.not_run
    );
    if sm.known_fail > 0 {
        s += "FAIL*: the criterion or goal is not met because of a known, documented defect of the reference data (the `known` flag of the case's rows in src/verify/cases.rs); shown, never relaxed, but not counted in the exit status.\n";
    }
    s += if sm.ok() {
        if sm.known_fail > 0 {
            "exit status 0: every criterion and goal met except the known discrepancies above.\n"
        } else {
            "exit status 0: every criterion and goal met.\n"
        }
    } else {
        "exit status 1: a criterion or goal failed (FAIL) or a case did not run.\n"
    };
    s
}

/// Prints the criteria table; returns the summary.
pub fn print_table(results: &[CaseResult]) -> Summary {
    print!("{}", format_table(results));
    Summary::of(results)
}

#[cfg(test)]
mod tests {
    use super::super::Check;
    use super::*;

    const G: Goal = Goal {
        value: 1e-5,
        label: "a label",
        rationale: "why the number is what it is",
    };

    fn check(max_error: f64, criterion: Option<f64>, goal: Option<f64>, known: bool) -> Check {
        let mut c = Check::new("x", "q", max_error, "m");
        c.with_criterion(criterion)
            .with_goal(goal.map(|value| Goal { value, ..G }))
            .with_known(known.then_some("reference rows defect (test)"));
        c
    }

    #[test]
    fn outcomes_and_exit_status() {
        assert_eq!(
            check(1e-4, Some(1e-3), Some(1e-5), false).outcome(),
            Outcome::Fail
        );
        assert_eq!(
            check(1e-6, Some(1e-3), Some(1e-5), false).outcome(),
            Outcome::Pass
        );
        assert_eq!(
            check(5.2, Some(0.1), Some(1e-2), true).outcome(),
            Outcome::KnownFail
        );
        assert_eq!(check(1e-3, Some(0.1), None, true).outcome(), Outcome::Pass);
        assert_eq!(check(1e-3, None, None, false).outcome(), Outcome::Info);
        assert_eq!(
            check(f64::NAN, None, None, false).outcome(),
            Outcome::Fail,
            "NaN never passes"
        );
        let mk = |checks: Vec<Check>, not_run: Option<String>| CaseResult {
            case: "x".into(),
            checks,
            not_run,
            ..Default::default()
        };
        let known_only = vec![mk(
            vec![
                check(5.2, Some(0.1), None, true),
                check(0.0, Some(1.0), None, false),
            ],
            None,
        )];
        let s = Summary::of(&known_only);
        assert_eq!((s.pass, s.fail, s.known_fail), (1, 0, 1));
        assert!(s.ok());
        let table = format_table(&known_only);
        assert!(
            table.contains("FAIL*") && table.contains("known: reference rows defect (test)"),
            "{table}"
        );
        assert!(table.contains("exit status 0"));
        let real = vec![mk(vec![check(2.0, Some(1.0), None, false)], None)];
        assert!(!Summary::of(&real).ok());
        assert!(format_table(&real).contains("exit status 1"));
        let not_run = vec![mk(vec![], Some("model X unavailable".into()))];
        assert!(!Summary::of(&not_run).ok());
        assert!(format_table(&not_run).contains("NOT RUN: model X unavailable"));
    }

    #[test]
    fn the_goal_column_prints_value_and_label_aligned() {
        assert_eq!(goal_text(Some(G)), " 1.0e-5 (a label)");
        assert_eq!(goal_text(None), "      -");
        let long = Goal {
            value: 1e-10,
            label: "a much longer label",
            ..G
        };
        let r = CaseResult {
            case: "x".into(),
            checks: vec![
                check(1e-6, None, Some(1e-5), false),
                Check {
                    goal: Some(long),
                    ..check(1e-11, None, None, false)
                },
                check(1e-6, None, None, false),
            ],
            ..Default::default()
        };
        let table = format_table(&[r]);
        let lines: Vec<&str> = table.lines().take(4).collect();
        assert!(lines[0].contains("goal (grounds)"), "{table}");
        assert!(
            lines[2].contains("1.0e-10 (a much longer label)  pass"),
            "{table}"
        );
        // The result column starts at the same place on every line.
        let at = |l: &str, w: &str| l.find(w).unwrap();
        assert_eq!(at(lines[0], "result"), at(lines[1], "pass"), "{table}");
        assert_eq!(at(lines[1], "pass"), at(lines[3], "info"), "{table}");
        assert!(
            !table.contains("why the number"),
            "the rationale is the report's"
        );
    }
}
