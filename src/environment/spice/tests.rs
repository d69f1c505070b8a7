//! Cross-checks of the kernel reader against independent references (jplephem and CSPICE
//! tables in `tests/data/`, the compact-format reader, the DE421 libration angles) and its errors.

use super::*;
use crate::environment::ephemeris::Ephemeris;
use crate::math::{rot_x, rot_z, rotation_angle_between, Mat3};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data")
        .join(name)
}
fn table(name: &str) -> Vec<std::collections::HashMap<String, f64>> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name);
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(&p)
        .expect("open table");
    let header: Vec<String> = rdr
        .headers()
        .expect("header")
        .iter()
        .map(String::from)
        .collect();
    rdr.records()
        .map(|r| {
            let r = r.expect("row");
            header
                .iter()
                .cloned()
                .zip(r.iter().map(|s| s.trim().parse::<f64>().expect("number")))
                .collect()
        })
        .collect()
}
fn v3(row: &std::collections::HashMap<String, f64>, prefix: &str, suffix: &str) -> Vec3 {
    let g = |a: &str| row[&format!("{prefix}{a}{suffix}")];
    Vec3::new(g("x"), g("y"), g("z"))
}

fn de440() -> Kernels {
    Kernels::load(&[data("de440_2024_2031.bsp")]).expect("load DE440 SPK")
}
fn lunar() -> Kernels {
    Kernels::load(&[
        data("de440_2024_2031.bsp"),
        data("moon_pa_de421_2024_2031.bpc"),
    ])
    .expect("load lunar kernels")
}

#[test]
fn reads_the_shipped_kernels() {
    let k = lunar();
    assert_eq!(k.files().len(), 2);
    assert_eq!(k.files()[0].kind, DafKind::Spk);
    assert_eq!(k.files()[1].kind, DafKind::Pck);
    let mut targets: Vec<(i32, i32)> = k.spk.iter().map(|s| (s.target, s.center)).collect();
    targets.sort();
    assert_eq!(targets, vec![(3, 0), (10, 0), (301, 3), (399, 3)]);
    assert_eq!(k.pck.len(), 1);
    assert_eq!(k.pck[0].body, 31006);
    // Layout facts of docs/spice-kernels.md.
    let n = |t: i32| k.spk.iter().find(|s| s.target == t).unwrap().data.n_coef();
    assert_eq!((n(10), n(3), n(301), n(399)), (11, 13, 13, 13));
    assert_eq!(k.pck[0].data.n_coef(), 10);
    let s = &k.spk[0].data;
    assert_eq!(tdb_calendar(s.start_tdb_s), "2024-01-01 00:00:00.000 TDB");
    assert_eq!(tdb_calendar(s.end_tdb_s), "2031-01-01 00:00:00.000 TDB");
}

#[test]
fn calendar_dates() {
    assert_eq!(tdb_calendar(0.0), "2000-01-01 12:00:00.000 TDB");
    assert_eq!(tdb_calendar(-43_200.0), "2000-01-01 00:00:00.000 TDB");
    assert_eq!(
        tdb_calendar(-43_200.0 - 0.0001),
        "2000-01-01 00:00:00.000 TDB"
    );
    assert_eq!(tdb_calendar(-43_200.0 - 1.0), "1999-12-31 23:59:59.000 TDB");
    // 2024-02-29 (leap day) 06:30:15.25: days since J2000 noon.
    let d = (2_460_369.5 - 2_451_545.0) * 86_400.0 + 6.0 * 3600.0 + 30.0 * 60.0 + 15.25;
    assert_eq!(tdb_calendar(d), "2024-02-29 06:30:15.250 TDB");
    assert_eq!(
        tdb_calendar((2_415_020.5 - 2_451_545.0) * 86_400.0),
        "1900-01-01 00:00:00.000 TDB"
    );
    assert_eq!(
        tdb_calendar((2_488_069.5 - 2_451_545.0) * 86_400.0),
        "2100-01-01 00:00:00.000 TDB"
    );
}

/// (a) DE440 through the kernels against jplephem on NAIF's de440.bsp (47 epochs).
#[test]
fn de440_agrees_with_jplephem() {
    let k = de440();
    let rows = table("ephemeris_jplephem_de440.csv");
    assert_eq!(rows.len(), 47);
    let mut worst = [0.0f64; 8];
    for r in &rows {
        let t = r["tdb_j2000_s"];
        let cases = [
            (SUN, SSB, "sun_ssb_"),
            (EARTH, SSB, "earth_ssb_"),
            (MOON, SSB, "moon_ssb_"),
            (MOON, EARTH, "moon_earth_"),
        ];
        for (j, (tg, ob, pre)) in cases.into_iter().enumerate() {
            let (p, v) = k.state_km::<true>(tg, ob, t).unwrap();
            worst[2 * j] = worst[2 * j].max((p * 1e3 - v3(r, pre, "_m")).amax());
            worst[2 * j + 1] =
                worst[2 * j + 1].max((v * 1e3 - v3(r, &format!("{pre}v"), "_m_s")).amax());
        }
    }
    println!("kernel vs jplephem DE440 (max |Δ| per axis): Sun/SSB {:.2e} m {:.2e} m/s, Earth/SSB {:.2e} m {:.2e} m/s, Moon/SSB {:.2e} m {:.2e} m/s, Moon/Earth {:.2e} m {:.2e} m/s", worst[0], worst[1], worst[2], worst[3], worst[4], worst[5], worst[6], worst[7]);
    // Sun/SSB ≈ 1e9 m (ulp 1.2e-7 m), Earth and Moon/SSB ≈ 1.5e11 m (ulp 3e-5 m), Moon/Earth
    // ≈ 4e8 m (ulp 6e-8 m): a few ulp of each.
    assert!(worst[0] < 1e-6 && worst[6] < 1e-6, "{worst:?}");
    assert!(worst[2] < 1e-4 && worst[4] < 1e-4, "{worst:?}");
    assert!(
        worst.iter().skip(1).step_by(2).all(|&d| d < 1e-10),
        "{worst:?}"
    );
}

/// The lunar cases' epochs and windows (the tables' first 24 rows are the case grids: CC03,
/// CC04/CC05A every 2 h to 8 h, CC08, CC08A daily to 7 days) sampled every 10 minutes.
fn case_window_epochs() -> Vec<f64> {
    let cc03 = 806_196_276.48; // 2025-07-15 11:23:27.30 UTC + 69.184 s
    let cc04 = 823_113_792.69; // 2026-01-28 06:42:03.51 UTC + 69.184 s
    let cc08a = cc04 + 3.0 * 86_400.0 + 3.0 * 3600.0;
    let mut v = Vec::new();
    for (t0, span) in [
        (cc03, 28_800.0),
        (cc04, 7.0 * 86_400.0),
        (cc08a, 7.0 * 86_400.0),
    ] {
        let mut t = t0;
        while t <= t0 + span {
            v.push(t);
            t += 600.0;
        }
    }
    v
}

/// (a) DE440 kernel path vs the compact `de440_2024_2031.bin` path: geocentric Sun and Moon.
#[test]
fn de440_kernels_equal_the_compact_file() {
    let k = de440();
    let e = Ephemeris::load(data("de440_2024_2031.bin")).unwrap();
    let rows = table("ephemeris_jplephem_de440.csv");
    // The case-window starts of the table must be those sampled below.
    let first = rows[0]["tdb_j2000_s"];
    let epochs: Vec<f64> = case_window_epochs()
        .into_iter()
        .chain(rows.iter().map(|r| r["tdb_j2000_s"]))
        .collect();
    assert!(
        epochs.iter().any(|&t| (t - first).abs() < 1e-3),
        "case start {first} not sampled"
    );
    // |Δ| per component in units of the ulp of the vector's length: the rounding of sums
    // of terms of that size, whatever the component's own size.
    let ulps = |a: &Vec3, b: &Vec3| -> f64 {
        let m = a.norm().max(b.norm());
        let ulp = f64::from_bits(m.to_bits() + 1) - m;
        (a - b).amax() / ulp
    };
    let mut w = [0.0f64; 7];
    for &t in &epochs {
        let a = k.geocentric_sun_moon_j2000(t).unwrap();
        let b = e.geocentric_sun_moon_j2000(t).unwrap();
        w[0] = w[0].max((a.sun_pos_m - b.sun_pos_m).amax());
        w[1] = w[1].max((a.moon_pos_m - b.moon_pos_m).amax());
        w[2] = w[2].max((a.sun_vel_m_s - b.sun_vel_m_s).amax());
        w[3] = w[3].max((a.moon_vel_m_s - b.moon_vel_m_s).amax());
        w[4] = w[4].max(ulps(&a.sun_pos_m, &b.sun_pos_m));
        // The Sun about the barycentre, both files' own segment (≈ 1e9 m: resolved to 1e-7 m).
        let (s_k, _) = k.state_km::<false>(SUN, SSB, t).unwrap();
        let (s_c, _) = e
            .state_km(crate::environment::ephemeris::Body::Sun, t)
            .unwrap();
        w[5] = w[5].max((s_k - s_c).amax() * 1e3);
        let (emb_k, _) = k.state_km::<false>(EARTH_MOON_BARYCENTER, SSB, t).unwrap();
        let (emb_c, _) = e
            .state_km(crate::environment::ephemeris::Body::EarthMoonBarycenter, t)
            .unwrap();
        w[6] = w[6].max(ulps(&(emb_k * 1e3), &(emb_c * 1e3)));
        let (ps, pm) = k.geocentric_sun_moon_positions_j2000(t).unwrap();
        assert_eq!((ps, pm), (a.sun_pos_m, a.moon_pos_m));
        // The four-segment shortcut is the general chain to the bit.
        let (gs, gsv) = k.state_km::<true>(SUN, EARTH, t).unwrap();
        let (gm, gmv) = k.state_km::<true>(MOON, EARTH, t).unwrap();
        assert_eq!((gs * 1e3, gsv * 1e3), (a.sun_pos_m, a.sun_vel_m_s));
        assert_eq!((gm * 1e3, gmv * 1e3), (a.moon_pos_m, a.moon_vel_m_s));
    }
    println!(
        "kernel vs compact DE440, {} epochs: geocentric Sun {:.2e} m ({} ulp), Moon {:.2e} m, Sun vel {:.2e} m/s, Moon vel {:.2e} m/s; Sun/SSB {:.2e} m, EMB/SSB {} ulp",
        epochs.len(), w[0], w[4], w[1], w[2], w[3], w[5], w[6]
    );
    // Moon about the Earth (≈ 4e8 m) and Sun about the barycentre: within 1e-6 m.
    assert!(w[1] <= 1e-6 && w[5] <= 1e-6, "{w:?}");
    // The geocentric Sun and the EMB (≈ 1.5e11 m, one ulp 3.05e-5 m) cannot be compared to
    // 1e-6 m in f64: both paths round there. They agree to the last two bits.
    assert!(w[4] <= 2.0 && w[6] <= 2.0, "{w:?}");
    assert!(w[2] < 1e-10 && w[3] < 1e-10, "{w:?}");
}

fn m_313(phi: f64, theta: f64, psi: f64) -> Mat3 {
    rot_z(psi) * rot_x(theta) * rot_z(phi)
}

/// (b) Moon PA from the BPC against CSPICE on the same file and against R3(ψ)R1(θ)R3(φ) of
/// the extended-precision DE421 libration angles (47 epochs).
#[test]
fn moon_pa_agrees_with_cspice_and_the_libration_angles() {
    let k = lunar();
    let cs = table("moon_pa_cspice_de421.csv");
    let lib = table("librations_jplephem_de421.csv");
    assert!(cs.len() >= 20 && cs.len() == lib.len());
    let (mut d_cs, mut d_lib, mut d_w_cs, mut d_w_lib) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut d_ang = [0.0f64; 3];
    let mut d_rate = [0.0f64; 3];
    for (c, l) in cs.iter().zip(&lib) {
        let t = c["tdb_j2000_s"];
        assert_eq!(t, l["tdb_j2000_s"]);
        let o = k.moon_pa(t).unwrap();
        let m_cs = Mat3::from_row_slice(&[
            c["m00"], c["m01"], c["m02"], c["m10"], c["m11"], c["m12"], c["m20"], c["m21"],
            c["m22"],
        ]);
        d_cs = d_cs.max(rotation_angle_between(&o.m_j2000_to_body, &m_cs));
        let ang = [l["phi_rad"], l["theta_rad"], l["psi_rad"]];
        let rate = [l["phi_dot_rad_s"], l["theta_dot_rad_s"], l["psi_dot_rad_s"]];
        let m_lib = m_313(ang[0], ang[1], ang[2]);
        d_lib = d_lib.max(rotation_angle_between(&o.m_j2000_to_body, &m_lib));
        for i in 0..3 {
            d_ang[i] = d_ang[i].max((o.angles_rad[i] - ang[i]).abs());
            d_rate[i] = d_rate[i].max((o.rates_rad_s[i] - rate[i]).abs());
        }
        let w_cs = Vec3::new(
            c["omega_icrf_x_rad_s"],
            c["omega_icrf_y_rad_s"],
            c["omega_icrf_z_rad_s"],
        );
        d_w_cs = d_w_cs.max((o.omega_j2000_rad_s - w_cs).amax());
        let w_lib = Orientation::from_euler_313(ang, rate).omega_j2000_rad_s;
        d_w_lib = d_w_lib.max((o.omega_j2000_rad_s - w_lib).amax());
        // dM/dt = −[ω_body×]·M.
        let md = -crate::math::skew(&o.omega_body_rad_s) * o.m_j2000_to_body;
        assert!(
            (md - o.m_dot_j2000_to_body).amax() < 1e-20,
            "{}",
            (md - o.m_dot_j2000_to_body).amax()
        );
    }
    println!(
        "Moon PA, {} epochs: matrix vs CSPICE {d_cs:.2e} rad, vs libration angles {d_lib:.2e} rad; angles φ θ ψ {:.1e} {:.1e} {:.1e} rad, rates {:.1e} {:.1e} {:.1e} rad/s; ω vs CSPICE {d_w_cs:.1e}, vs angles {d_w_lib:.1e} rad/s",
        cs.len(), d_ang[0], d_ang[1], d_ang[2], d_rate[0], d_rate[1], d_rate[2]
    );
    assert!(d_cs <= 1e-12 && d_lib <= 1e-12, "{d_cs} {d_lib}");
    // ψ ≈ 5 000 rad: one ulp is 9.1e-13 rad; φ, θ are O(1).
    assert!(
        d_ang[0] < 1e-15 && d_ang[1] < 1e-15 && d_ang[2] <= 9.1e-13,
        "{d_ang:?}"
    );
    assert!(d_rate.iter().all(|&d| d < 1e-20), "{d_rate:?}");
    assert!(d_w_cs < 1e-19 && d_w_lib < 1e-20, "{d_w_cs} {d_w_lib}");
}

/// Clenshaw with the degree-0 term last against a plain sum in f64 of a small series, and the
/// derivative against a central difference.
#[test]
fn chebyshev_sums() {
    let c = [0.5, -0.25, 0.125, 0.0625, -0.03125];
    for &x in &[-1.0f64, -0.3, 0.0, 0.7, 1.0] {
        let t = [
            1.0,
            x,
            2.0 * x * x - 1.0,
            4.0 * x * x * x - 3.0 * x,
            8.0 * x.powi(4) - 8.0 * x * x + 1.0,
        ];
        let direct: f64 = c.iter().zip(t).map(|(a, b)| a * b).sum();
        assert!((spk::clenshaw(&c, x) - direct).abs() < 1e-15);
        let h = 1e-6;
        let fd = (spk::clenshaw(&c, x + h) - spk::clenshaw(&c, x - h)) / (2.0 * h);
        assert!((spk::clenshaw_derivative(&c, x) - fd).abs() < 1e-8, "{x}");
    }
}

/// Velocity is the derivative of position across record boundaries (Moon records: 4 days).
#[test]
fn rates_are_derivatives_of_positions() {
    let k = lunar();
    let boundary = (2_461_072.5 - 2_451_545.0) * 86_400.0;
    for t in [boundary, boundary - 1e-3, 8.0e8, 9.0e8] {
        let h = 1.0;
        // ψ (≈ 5 000 rad) is resolved to 9.1e-13 rad: a 100 s difference keeps its rounding
        // at 5e-15 and its truncation (ω³h²/6) at 3e-14, against |dM/dt| ≈ 2.7e-6 /s.
        let hm = 100.0;
        let a = k.geocentric_sun_moon_j2000(t - h).unwrap();
        let b = k.geocentric_sun_moon_j2000(t + h).unwrap();
        let c = k.geocentric_sun_moon_j2000(t).unwrap();
        assert!(((b.moon_pos_m - a.moon_pos_m) / (2.0 * h) - c.moon_vel_m_s).norm() < 1e-5);
        assert!(((b.sun_pos_m - a.sun_pos_m) / (2.0 * h) - c.sun_vel_m_s).norm() < 1e-4);
        let oa = k.moon_pa(t - hm).unwrap();
        let ob = k.moon_pa(t + hm).unwrap();
        let oc = k.moon_pa(t).unwrap();
        let md = (ob.m_j2000_to_body - oa.m_j2000_to_body) / (2.0 * hm);
        let d = (md - oc.m_dot_j2000_to_body).amax();
        assert!(d < 1e-13, "{d}");
    }
}

// --- errors ------------------------------------------------------------------------------------

fn err_of(r: Result<Kernels, SpiceError>) -> String {
    r.expect_err("must fail").to_string()
}

#[test]
fn missing_body_names_the_body_and_the_files() {
    let k = lunar();
    let e = k.state_km::<false>(499, EARTH, 8.0e8).unwrap_err();
    let m = e.to_string();
    assert!(matches!(e, SpiceError::MissingBody { .. }), "{m}");
    assert!(
        m.contains("Mars (499)") && m.contains("de440_2024_2031.bsp"),
        "{m}"
    );
    // Only a BPC given: the Sun is missing, and the message says there is no SPK.
    let bpc = Kernels::load(&[data("moon_pa_de421_2024_2031.bpc")]).unwrap();
    let m = bpc
        .geocentric_sun_moon_positions_j2000(8.0e8)
        .unwrap_err()
        .to_string();
    assert!(
        m.contains("Sun (10)")
            && m.contains("no SPK among")
            && m.contains("moon_pa_de421_2024_2031.bpc"),
        "{m}"
    );
    // Only an SPK given: no lunar orientation.
    let m = de440().moon_pa(8.0e8).unwrap_err().to_string();
    assert!(
        m.contains("lunar principal-axis") && m.contains("no binary PCK among"),
        "{m}"
    );
}

#[test]
fn epoch_outside_coverage_names_the_file_and_its_coverage() {
    let k = lunar();
    let t = (2_462_867.5 + 10.0 - 2_451_545.0) * 86_400.0; // 2031-01-11
    let e = k.geocentric_sun_moon_j2000(t).unwrap_err();
    let m = e.to_string();
    assert!(matches!(e, SpiceError::OutsideCoverage { .. }), "{m}");
    assert!(
        m.contains(
            "de440_2024_2031.bsp: 2024-01-01 00:00:00.000 TDB .. 2031-01-01 00:00:00.000 TDB"
        ) && m.contains("2031-01-11 00:00:00.000 TDB"),
        "{m}"
    );
    let m = k.moon_pa(-1.0e9).unwrap_err().to_string();
    assert!(
        m.contains("moon_pa_de421_2024_2031.bpc: 2024-01-01") && m.contains("1968-"),
        "{m}"
    );
    assert!(k.check_covers(8.0e8, t).is_err());
    assert!(k.check_covers(8.0e8, 8.1e8).is_ok());
    assert!(k.geocentric_sun_moon_j2000(f64::NAN).is_err());
    // The claimed ends are inside, one millisecond beyond is not.
    let end = k.spk[0].data.end_tdb_s;
    assert!(k.geocentric_sun_moon_j2000(end).is_ok());
    assert!(k.geocentric_sun_moon_j2000(end + 1e-3).is_err());
}

#[test]
fn wrong_or_damaged_files_are_refused() {
    let dir = std::env::temp_dir().join(format!("sixdof-spice-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, b: &[u8]| {
        let p = dir.join(name);
        std::fs::write(&p, b).unwrap();
        p
    };
    let spk = std::fs::read(data("de440_2024_2031.bsp")).unwrap();
    // Not a DAF.
    let m = err_of(Kernels::load(&[data("earth_GEMT1.gfc")]));
    assert!(
        m.contains("earth_GEMT1.gfc") && m.contains("not a DAF file"),
        "{m}"
    );
    let m = err_of(Kernels::load(&[data("de440_2024_2031.bin")]));
    assert!(m.contains("not a DAF file"), "{m}");
    // Big-endian.
    let mut big = spk.clone();
    big[88..96].copy_from_slice(b"BIG-IEEE");
    let m = err_of(Kernels::load(&[write("big.bsp", &big)]));
    assert!(m.contains("big.bsp") && m.contains("big-endian"), "{m}");
    // Truncated: in the file record, and inside the arrays.
    let m = err_of(Kernels::load(&[write("cut1.bsp", &spk[..500])]));
    assert!(m.contains("cut1.bsp") && m.contains("truncated"), "{m}");
    let m = err_of(Kernels::load(&[write("cut2.bsp", &spk[..spk.len() / 2])]));
    assert!(m.contains("cut2.bsp") && m.contains("truncated"), "{m}");
    // Text-mode transfer.
    let mut ftp = spk.clone();
    ftp[707] = b'\n';
    let m = err_of(Kernels::load(&[write("ftp.bsp", &ftp)]));
    assert!(m.contains("FTP"), "{m}");
    // Other DAF types and text kernels.
    let mut ck = spk.clone();
    ck[..8].copy_from_slice(b"DAF/CK  ");
    let m = err_of(Kernels::load(&[write("x.bc", &ck)]));
    assert!(m.contains("x.bc") && m.contains("'DAF/CK'"), "{m}");
    let m = err_of(Kernels::load(&[write(
        "naif.tls",
        b"KPL/LSK\n\\begindata\nDELTET/DELTA_T_A = 32.184\n",
    )]));
    assert!(m.contains("text kernel"), "{m}");
    // An SPK whose identification word claims PCK: NI does not match.
    let mut as_pck = spk.clone();
    as_pck[..8].copy_from_slice(b"DAF/PCK ");
    let m = err_of(Kernels::load(&[write("fake.bpc", &as_pck)]));
    assert!(m.contains("NI = 6") && m.contains("binary PCK"), "{m}");
    // A segment of an unsupported type: change the first summary's type word.
    let fward = u32::from_le_bytes(spk[76..80].try_into().unwrap()) as usize;
    let s0 = (fward - 1) * 1024 + 24;
    let mut t3 = spk.clone();
    t3[s0 + 16 + 12..s0 + 16 + 16].copy_from_slice(&3i32.to_le_bytes());
    let m = err_of(Kernels::load(&[write("t3.bsp", &t3)]));
    assert!(m.contains("t3.bsp") && m.contains("SPK data type 3"), "{m}");
    // Missing file.
    let m = err_of(Kernels::load(&["/nonexistent/de440.bsp"]));
    assert!(
        m.contains("/nonexistent/de440.bsp") && m.contains("cannot read"),
        "{m}"
    );
    assert!(matches!(
        Kernels::load_list(&[], Path::new("")),
        Err(SpiceError::Empty)
    ));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn meta_kernel_loads_its_list() {
    let dir = std::env::temp_dir().join(format!("sixdof-mk-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let data_dir = data("");
    let lsk = dir.join("naif0012.tls");
    std::fs::write(&lsk, "KPL/LSK\n\\begindata\nDELTET/DELTA_T_A = 32.184\n").unwrap();
    let mk = format!(
        "KPL/MK\n\nA meta-kernel; text outside data blocks is ignored: KERNELS_TO_LOAD = ( 'nope' )\n\n\\begindata\n\n   PATH_VALUES  = ( '{}' )\n   PATH_SYMBOLS = ( 'D' )\n   KERNELS_TO_LOAD = ( 'naif0012.tls',\n                       '$D/de440_+'\n                       '2024_2031.bsp' )\n   KERNELS_TO_LOAD += '$D/moon_pa_de421_2024_2031.bpc'\n\n\\begintext\n\nEnd.\n",
        data_dir.display().to_string().trim_end_matches('/')
    );
    let p = dir.join("lunar.tm");
    std::fs::write(&p, &mk).unwrap();
    let k = Kernels::load(&[&p]).unwrap();
    assert_eq!(k.files().len(), 2);
    assert!(k.files()[0].path.ends_with("de440_2024_2031.bsp"));
    assert!(k.files()[1].path.ends_with("moon_pa_de421_2024_2031.bpc"));
    assert_eq!(k.skipped().len(), 1);
    let direct = lunar();
    assert_eq!(
        k.geocentric_sun_moon_j2000(8.1e8).unwrap(),
        direct.geocentric_sun_moon_j2000(8.1e8).unwrap()
    );
    assert_eq!(k.moon_pa(8.1e8).unwrap(), direct.moon_pa(8.1e8).unwrap());
    // Errors: an undefined symbol, no list.
    std::fs::write(
        &p,
        "KPL/MK\n\\begindata\nKERNELS_TO_LOAD = ( '$X/a.bsp' )\n",
    )
    .unwrap();
    let m = err_of(Kernels::load(&[&p]));
    assert!(
        m.contains("lunar.tm") && m.contains("undefined path symbol"),
        "{m}"
    );
    std::fs::write(&p, "KPL/MK\n\\begindata\nPATH_VALUES = ( 'a' )\n").unwrap();
    let m = err_of(Kernels::load(&[&p]));
    assert!(m.contains("no KERNELS_TO_LOAD"), "{m}");
    std::fs::write(
        &p,
        "KPL/MK\n\\begindata\nPATH_VALUES = ( 'a' )\nKERNELS_TO_LOAD = 'x.bsp'\n",
    )
    .unwrap();
    let m = err_of(Kernels::load(&[&p]));
    assert!(m.contains("0 PATH_SYMBOLS but 1 PATH_VALUES"), "{m}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn later_kernels_take_precedence() {
    // The same file twice: the second file's segments are used (SPICE's rule), same values.
    let f = data("de440_2024_2031.bsp");
    let k = Kernels::load(&[&f, &f]).unwrap();
    let s = k.spk_segment(SUN, 8.0e8).unwrap();
    assert_eq!(s.file, 1);
    assert_eq!(
        split_kernel_list(" a.bsp, b.bpc;c.tm ;; "),
        vec!["a.bsp", "b.bpc", "c.tm"]
    );
}
