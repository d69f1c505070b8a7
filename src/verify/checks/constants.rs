//! Case 1: the Earth constants the simulation uses against the scenario book's values.

use super::{Ctx, Findings};
use crate::sim::scenario::Scenario;
use std::io::Write;

/// Scenario-book values of the Earth constants (case 1).
const BOOK_CONSTANTS: [(&str, f64, &str); 4] = [
    ("Earth μ", 3.986004415e14, "m3/s2"),
    ("equatorial radius", 6_378_137.0, "m"),
    ("flattening", 1.0 / 298.257223563, "1"),
    ("rotation rate", 7.292115146706388e-5, "rad/s"),
];

/// The constants the simulation uses, in the order of [`BOOK_CONSTANTS`].
fn ours(sc: &Scenario) -> [f64; 4] {
    [
        sc.earth.mu_m3_s2,
        crate::frames::geodetic::WGS84.a_m,
        crate::frames::geodetic::WGS84.f,
        crate::frames::earth_orientation::EARTH_ROTATION_RATE_RAD_S,
    ]
}

/// Each constant against the book's value, exactly (criterion 0).
pub fn check(cx: &Ctx, out: &mut Findings) {
    for ((name, book, unit), v) in BOOK_CONSTANTS.iter().zip(ours(cx.sc)) {
        out.constants.push((name.to_string(), v, unit));
        out.push(
            &format!("{name} = {v:e} vs scenario book"),
            (v - book).abs(),
            unit,
        )
        .with_criterion(Some(0.0))
        .with_note(Some(format!(
            "logged at t = 0 and {} s",
            cx.sc.run.duration_s
        )));
    }
    out.notes.push(
        "case 1 flies no vehicle: it logs the Earth constants (`sixdof run --case 1`)".into(),
    );
}

/// Case 1: the Earth constants at t = 0 and at the final time.
pub fn write_constants_csv<W: Write>(mut w: W, sc: &Scenario) -> std::io::Result<()> {
    writeln!(
        w,
        "time,mu_m3_s2,equatorialRadius_m,flattening,rotationRate_rad_s"
    )?;
    for t in [0.0, sc.run.duration_s] {
        let [mu, a, f, w_e] = ours(sc);
        writeln!(w, "{t:?},{mu:?},{a:?},{f:?},{w_e:?}")?;
    }
    Ok(())
}
