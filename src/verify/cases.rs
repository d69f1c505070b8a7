//! The verification's case table: for every case of the library, the references it is checked
//! against (in the order the checks run), the scenario book's criteria and the project's goals,
//! each goal with the words of what its number is grounded on.
//!
//! Adding a case with reference rows is one line in [`CASES`] plus the file in `tests/data/`:
//! `case("11A", BOOK_6, &[Ref::Rows(Rows::file("RUN_11A_state_rows.csv")), ADAPTIVE]),`
//! (goals, if any, in a `Rows { goals: RowGoals { .. }, .. }` constant beside the others). A new
//! kind of reference is a [`Ref`] variant and one small function in [`super::checks`].

use std::f64::consts::PI;

/// A project goal: the bound, a few words on its grounds (the printed table's goal column) and
/// the full rationale (the HTML report).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Goal {
    pub value: f64,
    pub label: &'static str,
    pub rationale: &'static str,
}

/// The scenario book's per-point criteria of a case ("Success criteria of the originating
/// comparison process", `NESC_ORBITAL_CASES.md`) that the checks use.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Criteria {
    pub position_m: Option<f64>,
    pub semi_major_axis_m: Option<f64>,
    pub attitude_rad: Option<f64>,
}

/// A known, documented discrepancy of a reference's data: its failing checks are `FAIL*`
/// (shown, never relaxed, not counted in the exit status).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Known {
    /// Short note on the affected checks.
    pub note: &'static str,
    /// The case note of the report: what differs and where it is documented.
    pub explanation: &'static str,
}

/// Goals of the comparisons with reference rows (drag only where the scenario has drag).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RowGoals {
    pub position: Option<Goal>,
    pub velocity: Option<Goal>,
    pub attitude: Option<Goal>,
    pub rate: Option<Goal>,
    pub drag: Option<Goal>,
}

impl RowGoals {
    pub const NONE: RowGoals = RowGoals {
        position: None,
        velocity: None,
        attitude: None,
        rate: None,
        drag: None,
    };
}

/// Reference rows of a case: the file in `tests/data/`, the goals, and a known discrepancy of
/// the data on its translational checks (position, velocity, acceleration).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rows {
    pub file: &'static str,
    pub goals: RowGoals,
    pub known: Option<Known>,
    /// What the comparison shows, for the report's case notes (information cases).
    pub note: Option<&'static str>,
}

impl Rows {
    /// Rows without goals or known discrepancy (the book's criteria still apply).
    pub const fn file(file: &'static str) -> Rows {
        Rows {
            file,
            goals: RowGoals::NONE,
            known: None,
            note: None,
        }
    }
}

/// A reference a case is checked against; each kind has one function in [`super::checks`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ref {
    /// The Earth constants against the book's values; the case flies no vehicle (no run).
    Constants,
    /// The two-body solution from the first row's state; the goal bounds position and
    /// semi-major axis.
    Kepler(Option<Goal>),
    /// The reference simulation's state rows.
    Rows(Rows),
    /// The reference's Earth-orientation rows (GAST, Earth-fixed position); goal on GAST.
    Rnp {
        file: &'static str,
        gast: Option<Goal>,
    },
    /// The case's gravity field alone at the reference's logged rows (state rows with the
    /// Earth-orientation rows' matrices); goal on the acceleration residual.
    FieldAtRows {
        state: &'static str,
        rnp: &'static str,
        goal: Goal,
    },
    /// The linear gravity-gradient libration theory (the case runs with 5 s rows); the goal
    /// bounds the relative period and amplitude errors.
    Libration(Goal),
    /// Another case whose rotational state this one must equal at every row.
    Sibling {
        case: &'static str,
        note: &'static str,
        quaternion: Goal,
        rate: Goal,
    },
    /// Orbital energy and angular momentum drift; with `rotational`, the torque-free rotation's
    /// too.
    Conservation { rotational: bool },
    /// An independent adaptive high-order run of the same model (the integration error); goal
    /// on position. The book's criteria apply here where no other reference compares the
    /// quantity.
    Adaptive(Option<Goal>),
    /// The torque-free body's rotational kinetic energy and inertial angular momentum (any
    /// gravity: no torque acts), with the goal on both relative drifts.
    TorqueFree(Goal),
    /// The case again with a point-mass central body: orbital energy and angular momentum.
    PointMassOrbit,
    /// A VO-initialised body's pitch against the orbit's own rate (principal axes).
    VoAttitude(Goal),
    /// The case again with the field truncated to this degree and order: the difference.
    FieldDegree(usize),
    /// The case again with the Moon's PA frame turned by 1e-6 rad: the difference.
    FrameSensitivity,
}

/// One case of the table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case {
    pub id: &'static str,
    pub book: Criteria,
    pub refs: &'static [Ref],
}

impl Case {
    /// Whether the case is run (every reference but the constants needs the rows).
    pub fn needs_run(&self) -> bool {
        self.refs.iter().any(|r| *r != Ref::Constants)
    }

    /// Whether a reference other than the adaptive run compares the position.
    pub fn position_referenced(&self) -> bool {
        self.refs
            .iter()
            .any(|r| matches!(r, Ref::Rows(_) | Ref::Kepler(_)))
    }

    /// Whether a reference other than the adaptive run compares the attitude.
    pub fn attitude_referenced(&self) -> bool {
        self.refs.iter().any(|r| matches!(r, Ref::Rows(_)))
    }

    /// The case's reference rows, if it has them.
    pub fn rows(&self) -> Option<&'static Rows> {
        self.refs.iter().find_map(|r| match r {
            Ref::Rows(rows) => Some(rows),
            _ => None,
        })
    }
}

const fn case(id: &'static str, book: Criteria, refs: &'static [Ref]) -> Case {
    Case { id, book, refs }
}

const fn goal(value: f64, label: &'static str, rationale: &'static str) -> Goal {
    Goal {
        value,
        label,
        rationale,
    }
}

const DEG: f64 = PI / 180.0;

// The book's criteria (per point, whole trajectory).
const NONE: Criteria = Criteria {
    position_m: None,
    semi_major_axis_m: None,
    attitude_rad: None,
};
const BOOK_2: Criteria = Criteria {
    position_m: Some(1e-3),
    semi_major_axis_m: Some(1e-3),
    ..NONE
};
const BOOK_3: Criteria = position(1e-1);
const BOOK_4: Criteria = position(1e-3);
const BOOK_5: Criteria = position(1e-3);
const BOOK_6: Criteria = position(1e-1);
const BOOK_7: Criteria = position(10.0);
/// Cases 8, 9 and 10: J2000 → body attitude 0.1° per axis.
const BOOK_8_9_10: Criteria = Criteria {
    attitude_rad: Some(0.1 * DEG),
    ..NONE
};

const fn position(m: f64) -> Criteria {
    Criteria {
        position_m: Some(m),
        ..NONE
    }
}

// The goals and their grounds.
const KEPLER_RK4: Goal = goal(
    1e-5,
    "RK4 1/32 s error floor",
    "The integration-error floor: RK4 at the book's 1/32 s step leaves about 5e-6 m against the Kepler solution over the 8 h (Bulirsch–Stoer on increments 8e-8 m), so 1e-5 m is that floor with a factor of 2, 100× inside the book's 1e-3 m; tests/foundation.rs holds both integrators to it.",
);
const INTEGRATION_4: Goal = goal(
    1e-4,
    "10× inside the book",
    "The integration error a factor of ten inside the book's 1e-3 m for case 4, so that the book's criterion measures the models (Sun and Moon), not the integrator; estimated against an independent Bulirsch–Stoer run at rel_tol 1e-14.",
);
const GAST: Goal = goal(
    1e-10,
    "10× inside book's RNP 1e-9",
    "A factor of ten inside the book's 1e-9 for the elements of the precession–nutation–rotation matrix (case 2), on the angle that dominates them; 5× above the reference's own 1.8e-11 rad rounding (UT1 carried as one f64 Julian date).",
);
const HARMONICS_ROWS: Goal = goal(
    1e-5,
    "same field, RK4 floor",
    "The reference's own field (GGM05C 8×8 with its μ and R, C̄20 as given): what remains is the integration floor of RK4 at 1/32 s (case 2 against Kepler: 4.5e-6 m), so 1e-5 m is that floor with a factor of 2, 10 000× inside the book's 0.1 m.",
);
const HARMONICS_ROWS_VELOCITY: Goal = goal(
    1e-8,
    "position goal × n",
    "The 1e-5 m position goal carried to velocity at the orbit's mean motion n ≈ 1.1e-3 rad/s: 1e-5 m × n ≈ 1.1e-8 m/s, rounded down to 1e-8.",
);
const HARMONICS_ROWS_7A: Goal = goal(
    1e-4,
    "3B's goal + third body",
    "3B's field match plus the Sun and Moon on an elliptical orbit: the third-body model matches the reference's logged accelerations to 4e-14 m/s², the ephemeris is checked against jplephem to 1e-3 m; 1e-4 m leaves the elliptical orbit's larger round-off room (5× the 3B measurement) and is 100 000× inside the book's 10 m.",
);
const FIELD_AT_ROWS: Goal = goal(
    1e-11,
    "logged-orientation round-off",
    "The field alone at the reference's logged positions with its logged Earth orientation: each logged acceleration comes from the step's last RK stage, whose precession–nutation is the previous 60 s refresh's, which leaves 3.4e-12 m/s² (3.9e-14 with that stage's orientation; src/environment/gravity/reference_check.rs). Any field, μ, R, tide or degree difference is ≥ 2.4e-9 m/s².",
);
const DRAG_TRAJECTORY: Goal = goal(
    1e-1,
    "book's, drag to 2e-5",
    "The book's own 0.1 m for case 6: drag moves 6B by 5.2 km over the 8 h (drag on against off), so 0.1 m already holds the drag integral to 2e-5 of itself; the MET density is reproduced to 1e-7 at every row (README).",
);
const DRAG_PER_ROW: Goal = goal(
    1e-2,
    "drag model per row",
    "The drag acceleration within 1 % at every reference row: a check of the density, wind and area model independent of the trajectory (1 % of 6B's drag is about 50 m over the 8 h, so it names the model, not the orbit); the rows' logging convention leaves 5e-5.",
);
const LOADS_9D_RATIONALE: &str = "Below what switching the torque and force one 1/32 s step late does over the 8 h (5.2e-3 m, 7.3e-6 rad, 3.1e-9 rad/s): the goals tell a correct load schedule from one a step off.";
const LOADS_9D_POSITION: Goal = goal(1e-4, "< 1-step load shift", LOADS_9D_RATIONALE);
const LOADS_9D_ATTITUDE: Goal = goal(1e-6, "< 1-step load shift", LOADS_9D_RATIONALE);
const LOADS_9D_RATE: Goal = goal(1e-9, "< 1-step load shift", LOADS_9D_RATIONALE);
const LIBRATION_ATTITUDE: Goal = goal(
    0.01 * DEG,
    "10× inside the book",
    "A factor of ten inside the book's 0.1° attitude criterion for the libration cases.",
);
const LIBRATION_RATE: Goal = goal(
    1e-7,
    "attitude goal × ω_lib",
    "The 0.01° attitude goal carried to body rate at the pitch libration frequency 2π/3260 s ≈ 1.9e-3 rad/s: 1.7e-4 rad × 1.9e-3 rad/s ≈ 3e-7 rad/s, rounded down to 1e-7.",
);
const LIBRATION_THEORY: Goal = goal(
    1e-2,
    "linear theory, α² ≈ 0.8 %",
    "The linear libration theory neglects terms of order α² (α = 5° in pitch: 0.8 %); 1 % bounds what the linearisation leaves in the periods and amplitudes (the coupled out-of-plane amplitude, a second-order effect, is information only).",
);
const DECOUPLING_QUATERNION: Goal = goal(
    1e-15,
    "rounding level",
    "A force through the centre of mass cannot torque: 9C's rotation must equal 9A's to rounding, about 10 ulp of a unit quaternion component.",
);
const DECOUPLING_RATE: Goal = goal(
    1e-18,
    "rounding level",
    "A force through the centre of mass cannot torque: 9C's body rate must equal 9A's to rounding, about 100 ulp of 9A's 1e-4 rad/s.",
);

const LUNAR_INTEGRATION: Goal = goal(
    1e-2,
    "1 cm over the 7 days",
    "The integration error of the 7-day NRHO cases held to 1 cm, far inside what the lunar frame's own uncertainty moves these orbits (1e-6 rad of PA frame: up to 2.9 cm on CC08); estimated against an independent Bulirsch–Stoer run at rel_tol 1e-14 at the case's measured RK4 step.",
);
const TORQUE_FREE: Goal = goal(
    1e-12,
    "rounding over 604 800 steps",
    "A torque-free body conserves its rotational kinetic energy and inertial angular momentum exactly; 1e-12 relative is what rounding accumulates over the up to 604 800 RK4 steps of a lunar case (at the cases' steps the truncation error is far below it).",
);
const VO_RATE: Goal = goal(
    1e-2,
    "1 % of the pitch lag",
    "The body's pitch relative to VO must follow the integral of the difference between the orbit's own rate h/r² and the body's rate to 1 % of that lag (0.44° over 8 h on CC04); what remains is the slow precession of the orbit plane under the 8×8 field, second order in pitch.",
);

// The references of the cases that have more than the adaptive run.
const ADAPTIVE: Ref = Ref::Adaptive(None);
const ORBIT_CONSERVED: Ref = Ref::Conservation { rotational: false };
const ALL_CONSERVED: Ref = Ref::Conservation { rotational: true };
const ROWS_3B: Rows = Rows {
    goals: RowGoals {
        position: Some(HARMONICS_ROWS),
        velocity: Some(HARMONICS_ROWS_VELOCITY),
        ..RowGoals::NONE
    },
    ..Rows::file("RUN_3B_state_rows.csv")
};
const GLASS_3B: Rows = Rows {
    note: Some("The GLASS configuration: the seed paper's tool ran 3B on EGM2008 and reported about 10 m against the NESC simulations. EGM2008 8×8 here lands 2.1 m from the reference's 3B rows (GGM05C), a fifth of that figure; the rest of the paper's 10 m is its simplified Earth orientation. Nearly all of the 2.1 m is the permanent tide in C̄20 (EGM2008's file is tide-free, GGM05C zero-tide): with EGM2008's C̄20 moved to zero-tide the run lands 5.4 cm from the GGM05C run."),
    ..Rows::file("RUN_3B_state_rows.csv")
};
const FIELD_3B: Ref = Ref::FieldAtRows {
    state: "RUN_3B_state_rows.csv",
    rnp: "RUN_6B_rnp_rows.csv",
    goal: FIELD_AT_ROWS,
};
const ROWS_6B: Rows = Rows {
    goals: RowGoals {
        position: Some(DRAG_TRAJECTORY),
        drag: Some(DRAG_PER_ROW),
        ..RowGoals::NONE
    },
    ..Rows::file("RUN_6B_state_rows.csv")
};
const RNP_6B: Ref = Ref::Rnp {
    file: "RUN_6B_rnp_rows.csv",
    gast: Some(GAST),
};
const ROWS_7A: Rows = Rows {
    goals: RowGoals {
        position: Some(HARMONICS_ROWS_7A),
        ..RowGoals::NONE
    },
    ..Rows::file("RUN_7A_state_rows.csv")
};
const ROWS_9D: Rows = Rows {
    goals: RowGoals {
        position: Some(LOADS_9D_POSITION),
        attitude: Some(LOADS_9D_ATTITUDE),
        rate: Some(LOADS_9D_RATE),
        ..RowGoals::NONE
    },
    ..Rows::file("RUN_9D_state_rows.csv")
};
const ROWS_10D: Rows = Rows {
    goals: RowGoals {
        attitude: Some(LIBRATION_ATTITUDE),
        rate: Some(LIBRATION_RATE),
        ..RowGoals::NONE
    },
    ..Rows::file("RUN_10D_state_rows.csv")
};
const DECOUPLED_FROM_9A: Ref = Ref::Sibling {
    case: "9A",
    note: "9C (torque and force) vs 9A (torque only), every row",
    quaternion: DECOUPLING_QUATERNION,
    rate: DECOUPLING_RATE,
};

/// Every case of the library (`scenario::CASES`, same order), its book criteria and its
/// references in the order the checks run.
pub static CASES: &[Case] = &[
    case("1", NONE, &[Ref::Constants]),
    case(
        "2",
        BOOK_2,
        &[Ref::Kepler(Some(KEPLER_RK4)), ADAPTIVE, ORBIT_CONSERVED],
    ),
    case("3A", BOOK_3, &[ADAPTIVE]),
    case("3B", BOOK_3, &[Ref::Rows(ROWS_3B), FIELD_3B, ADAPTIVE]),
    // The GLASS configuration (EGM2008 8×8) against the 3B rows, as information: no criterion
    // or goal applies to a field the reference did not run.
    case("3B-egm2008", NONE, &[Ref::Rows(GLASS_3B), ADAPTIVE]),
    case("4", BOOK_4, &[Ref::Adaptive(Some(INTEGRATION_4))]),
    case("5A", BOOK_5, &[ADAPTIVE]),
    case("5B", BOOK_5, &[ADAPTIVE]),
    case("5C", BOOK_5, &[ADAPTIVE]),
    case("6A", BOOK_6, &[ADAPTIVE]),
    case("6B", BOOK_6, &[Ref::Rows(ROWS_6B), RNP_6B, ADAPTIVE]),
    case("6C", BOOK_6, &[ADAPTIVE]),
    case("6D", BOOK_6, &[ADAPTIVE]),
    case("7A", BOOK_7, &[Ref::Rows(ROWS_7A), ADAPTIVE]),
    case("7B", BOOK_7, &[ADAPTIVE]),
    case("7C", BOOK_7, &[ADAPTIVE]),
    case("7D", BOOK_7, &[ADAPTIVE]),
    case("8A", BOOK_8_9_10, &[ADAPTIVE, ALL_CONSERVED]),
    case("8B", BOOK_8_9_10, &[ADAPTIVE, ALL_CONSERVED]),
    case("8A-station", BOOK_8_9_10, &[ADAPTIVE, ALL_CONSERVED]),
    case("8B-station", BOOK_8_9_10, &[ADAPTIVE, ALL_CONSERVED]),
    case("9A", BOOK_8_9_10, &[ADAPTIVE]),
    case("9B", BOOK_8_9_10, &[ADAPTIVE]),
    case("9C", BOOK_8_9_10, &[DECOUPLED_FROM_9A, ADAPTIVE]),
    case("9D", BOOK_8_9_10, &[Ref::Rows(ROWS_9D), ADAPTIVE]),
    case(
        "10A",
        BOOK_8_9_10,
        &[Ref::Libration(LIBRATION_THEORY), ADAPTIVE],
    ),
    case("10B", BOOK_8_9_10, &[ADAPTIVE]),
    case(
        "10C",
        BOOK_8_9_10,
        &[Ref::Libration(LIBRATION_THEORY), ADAPTIVE],
    ),
    case("10D", BOOK_8_9_10, &[Ref::Rows(ROWS_10D), ADAPTIVE]),
    case("FULL", NONE, &[ADAPTIVE]),
    case("closed-loop", NONE, &[ADAPTIVE]),
    // The NESC lunar cases (Moon-centred): no reference rows are available.
    case(
        "CC03",
        NONE,
        &[
            ADAPTIVE,
            Ref::TorqueFree(TORQUE_FREE),
            Ref::FieldDegree(8),
            Ref::FrameSensitivity,
        ],
    ),
    case(
        "CC04",
        NONE,
        &[
            ADAPTIVE,
            Ref::TorqueFree(TORQUE_FREE),
            Ref::PointMassOrbit,
            Ref::VoAttitude(VO_RATE),
            Ref::FrameSensitivity,
        ],
    ),
    case(
        "CC05A",
        NONE,
        &[
            ADAPTIVE,
            Ref::TorqueFree(TORQUE_FREE),
            Ref::FrameSensitivity,
        ],
    ),
    case(
        "CC08",
        NONE,
        &[
            Ref::Adaptive(Some(LUNAR_INTEGRATION)),
            Ref::TorqueFree(TORQUE_FREE),
            Ref::FrameSensitivity,
        ],
    ),
    case(
        "CC08A",
        NONE,
        &[
            Ref::Adaptive(Some(LUNAR_INTEGRATION)),
            Ref::TorqueFree(TORQUE_FREE),
            Ref::FrameSensitivity,
        ],
    ),
];

/// The table's entry of a case.
pub fn case_entry(id: &str) -> Option<&'static Case> {
    CASES.iter().find(|c| c.id == id)
}

/// The goals of a case's comparison with reference rows (what `tests/reference_cases.rs`
/// asserts too), if the case has reference rows.
pub fn reference_row_goals(id: &str) -> Option<RowGoals> {
    case_entry(id).and_then(Case::rows).map(|r| r.goals)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::refdata::test_data_dir;
    use crate::sim::scenario;

    #[test]
    fn the_table_covers_exactly_the_case_library_in_its_order() {
        let table: Vec<&str> = CASES.iter().map(|c| c.id).collect();
        let library: Vec<&str> = scenario::CASES.iter().map(|(id, _)| *id).collect();
        assert_eq!(table, library);
        for c in CASES {
            let sc = scenario::case(c.id).unwrap();
            assert_eq!(sc.constants_only, !c.needs_run(), "{}", c.id);
            assert!(
                !c.needs_run() || c.refs.iter().any(|r| matches!(r, Ref::Adaptive(_))),
                "{}: every flown case has the integration-error estimate",
                c.id
            );
        }
    }

    #[test]
    fn every_reference_file_exists_and_every_one_is_used() {
        let declared: Vec<&str> = CASES
            .iter()
            .flat_map(|c| c.refs)
            .filter_map(|r| match r {
                Ref::Rows(rows) => Some(rows.file),
                Ref::Rnp { file, .. } => Some(*file),
                _ => None,
            })
            .collect();
        for f in &declared {
            assert!(test_data_dir().join(f).is_file(), "{f} missing");
        }
        for e in std::fs::read_dir(test_data_dir()).unwrap() {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            if name.starts_with("RUN_") {
                assert!(declared.contains(&name.as_str()), "{name} is in no case");
            }
        }
    }

    #[test]
    fn criteria_follow_the_book() {
        let book = |id: &str| case_entry(id).unwrap().book;
        assert_eq!(book("3B").position_m, Some(0.1));
        assert_eq!(book("7D").position_m, Some(10.0));
        assert_eq!(book("2").semi_major_axis_m, Some(1e-3));
        assert_eq!(book("8A-station").attitude_rad, Some(0.1f64.to_radians()));
        assert_eq!(book("10C").attitude_rad, Some(0.1f64.to_radians()));
        assert_eq!(book("FULL"), Criteria::default());
        assert_eq!(LIBRATION_ATTITUDE.value, 0.01f64.to_radians());
        let c2 = case_entry("2").unwrap();
        assert!(c2.position_referenced() && !c2.attitude_referenced());
        assert!(case_entry("9D").unwrap().attitude_referenced());
        assert!(!case_entry("9C").unwrap().position_referenced());
    }

    #[test]
    fn every_goal_states_its_grounds_in_words() {
        let mut goals = Vec::new();
        for c in CASES {
            for r in c.refs {
                match r {
                    Ref::Kepler(g) | Ref::Adaptive(g) | Ref::Rnp { gast: g, .. } => goals.push(*g),
                    Ref::Rows(rows) => {
                        let g = rows.goals;
                        goals.extend([g.position, g.velocity, g.attitude, g.rate, g.drag]);
                    }
                    Ref::Libration(g) | Ref::FieldAtRows { goal: g, .. } => goals.push(Some(*g)),
                    Ref::Sibling {
                        quaternion, rate, ..
                    } => goals.extend([Some(*quaternion), Some(*rate)]),
                    Ref::TorqueFree(g) | Ref::VoAttitude(g) => goals.push(Some(*g)),
                    Ref::Constants
                    | Ref::Conservation { .. }
                    | Ref::PointMassOrbit
                    | Ref::FieldDegree(_)
                    | Ref::FrameSensitivity => {}
                }
            }
        }
        let goals: Vec<Goal> = goals.into_iter().flatten().collect();
        // Goals of every place a goal can sit are collected.
        for g in [
            LUNAR_INTEGRATION,
            TORQUE_FREE,
            VO_RATE,
            KEPLER_RK4,
            INTEGRATION_4,
            GAST,
            DRAG_PER_ROW,
            LIBRATION_THEORY,
        ] {
            assert!(goals.contains(&g), "{g:?}");
        }
        assert!(goals.contains(&DECOUPLING_RATE) && goals.contains(&LOADS_9D_RATE));
        for g in goals {
            assert!(g.value.is_finite() && g.value > 0.0, "{g:?}");
            let n = g.label.chars().count();
            assert!((4..=28).contains(&n), "label length: {g:?}");
            // Parentheses would be ambiguous in the table's "value (label)".
            assert!(!g.label.contains(['(', ')']), "{g:?}");
            assert!(!g.label.contains("issue") && !g.rationale.contains("issue"));
            assert!(g.rationale.len() > 2 * g.label.len(), "{g:?}");
        }
    }
}
