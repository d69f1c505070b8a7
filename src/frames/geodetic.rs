//! Geodetic coordinates on a reference ellipsoid (WGS-84 by default): Earth-fixed Cartesian
//! position ↔ (geodetic latitude, longitude, height above the ellipsoid).
//!
//! Fixed → geodetic uses Bowring's parametric-latitude iteration, one update of the parametric
//! latitude (it converges cubically: what is left is round-off), and the height formula
//! `h = p cos φ + z sin φ − a √(1 − e² sin² φ)`, which divides by neither cos φ nor sin φ and is
//! therefore exact at the poles and the equator. Valid from well below the surface (−1 km tested)
//! to beyond geostationary altitude (40 000 km tested); not intended within ~50 km of the Earth's
//! centre, where the geodetic latitude stops being unique.

use crate::math::Vec3;

/// A biaxial reference ellipsoid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipsoid {
    /// Equatorial radius (m).
    pub a_m: f64,
    /// Flattening (a − b)/a.
    pub f: f64,
}

/// WGS-84: a = 6 378 137 m, 1/f = 298.257223563.
pub const WGS84: Ellipsoid = Ellipsoid {
    a_m: 6_378_137.0,
    f: 1.0 / 298.257_223_563,
};

/// Geodetic coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geodetic {
    /// Geodetic latitude (rad, [−π/2, π/2]).
    pub lat_rad: f64,
    /// East longitude (rad, (−π, π]); 0 on the polar axis.
    pub lon_rad: f64,
    /// Height above the ellipsoid along its normal (m).
    pub alt_m: f64,
}

/// Geodetic coordinates as the sines and cosines of latitude and longitude, for models that
/// need only those (MET): no arctangents, which sit at the head of MET's dependency chain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeodeticTrig {
    /// sin and cos of the geodetic latitude (cos ≥ 0).
    pub sin_lat: f64,
    pub cos_lat: f64,
    /// sin and cos of the east longitude (0 and 1 on the polar axis).
    pub sin_lon: f64,
    pub cos_lon: f64,
    /// Height above the ellipsoid along its normal (m).
    pub alt_m: f64,
}

impl GeodeticTrig {
    /// Of angles (the same point to within the rounding of their sines and cosines).
    pub fn from_angles(g: &Geodetic) -> Self {
        let (sin_lat, cos_lat) = g.lat_rad.sin_cos();
        let (sin_lon, cos_lon) = g.lon_rad.sin_cos();
        Self {
            sin_lat,
            cos_lat,
            sin_lon,
            cos_lon,
            alt_m: g.alt_m,
        }
    }

    /// The geodetic latitude, rad.
    pub fn lat_rad(&self) -> f64 {
        self.sin_lat.atan2(self.cos_lat)
    }
}

impl Ellipsoid {
    /// Polar radius b = a (1 − f) (m).
    pub fn b_m(&self) -> f64 {
        self.a_m * (1.0 - self.f)
    }
    /// First eccentricity squared e² = f (2 − f).
    pub fn e2(&self) -> f64 {
        self.f * (2.0 - self.f)
    }

    /// Earth-fixed position (m) of geodetic coordinates.
    pub fn to_fixed(&self, g: &Geodetic) -> Vec3 {
        let e2 = self.e2();
        let (s_lat, c_lat) = g.lat_rad.sin_cos();
        let (s_lon, c_lon) = g.lon_rad.sin_cos();
        let n = self.a_m / (1.0 - e2 * s_lat * s_lat).sqrt(); // prime-vertical radius
        let r_xy = (n + g.alt_m) * c_lat;
        Vec3::new(
            r_xy * c_lon,
            r_xy * s_lon,
            (n * (1.0 - e2) + g.alt_m) * s_lat,
        )
    }

    /// Geodetic coordinates of an Earth-fixed position (m).
    #[inline]
    pub fn from_fixed(&self, r: &Vec3) -> Geodetic {
        let n = self.normal(r);
        Geodetic {
            lat_rad: n.num.atan2(n.den),
            lon_rad: r.y.atan2(r.x),
            alt_m: n.alt_m,
        }
    }

    /// [`Self::from_fixed`] as sines and cosines: the latitude's from the normal's direction,
    /// the longitude's from the position's (x, y) / √(x² + y²).
    #[inline]
    pub fn trig_from_fixed(&self, r: &Vec3) -> GeodeticTrig {
        let n = self.normal(r);
        let (sin_lon, cos_lon) = if n.p > 0.0 {
            let inv_p = 1.0 / n.p;
            (r.y * inv_p, r.x * inv_p)
        } else {
            (0.0, 1.0)
        };
        GeodeticTrig {
            sin_lat: n.sin_lat,
            cos_lat: n.cos_lat,
            sin_lon,
            cos_lon,
            alt_m: n.alt_m,
        }
    }

    /// The ellipsoid's normal through an Earth-fixed position (m), and the height along it.
    ///
    /// Norms are plain `sqrt(x² + y²)`, not `hypot`: the squares of any position this is used
    /// for (|r| < 1e150 m) cannot overflow, and `hypot`'s overflow guard costs more than the
    /// rest of an iteration. Inlined: for a constant ellipsoid (WGS-84) b, e² and e′² fold
    /// into constants.
    #[inline]
    fn normal(&self, r: &Vec3) -> Normal {
        let (a, b, e2) = (self.a_m, self.b_m(), self.e2());
        let ep2 = e2 / (1.0 - e2); // second eccentricity squared
        let norm = |u: f64, v: f64| (u * u + v * v).sqrt();
        let p = norm(r.x, r.y);
        let z = r.z;
        // Bowring's iteration on the direction (cos β, sin β) of the parametric latitude of the
        // foot point, kept as a unit vector: no trigonometry, and no tan β to blow up at the
        // poles (p = 0 gives cos β = 0 exactly).
        let h0 = norm(a * z, b * p);
        let (sb, cb) = ((a * z) / h0, (b * p) / h0);
        // The normal's direction (num, den) from β, twice, with one update of β between, and no
        // convergence test: the iteration converges cubically. The first direction is off by
        // up to 1.3 mm of latitude (angle × |r|) at 400 km and 0.27 m at 40 000 km; the second
        // by round-off only (see the test against the iteration run to its fixed point).
        let normal = |sb: f64, cb: f64| (z + ep2 * b * sb * sb * sb, p - e2 * a * cb * cb * cb);
        let (sn, cn) = normal(sb, cb);
        let sn = (1.0 - self.f) * sn;
        let h = norm(sn, cn);
        let (num, den) = normal(sn / h, cn / h);
        // (num, den) points along the normal: its direction gives sin and cos of the latitude
        // without evaluating them from the angle.
        let hl = norm(num, den);
        let (sl, cl) = (num / hl, den / hl);
        let alt = p * cl + z * sl - a * (1.0 - e2 * sl * sl).sqrt();
        Normal {
            num,
            den,
            sin_lat: sl,
            cos_lat: cl,
            p,
            alt_m: alt,
        }
    }
}

/// What [`Ellipsoid::normal`] finds: the normal's direction unnormalised and as sine and cosine
/// of the latitude, the distance from the polar axis, and the height.
struct Normal {
    num: f64,
    den: f64,
    sin_lat: f64,
    cos_lat: f64,
    p: f64,
    alt_m: f64,
}

/// WGS-84 geodetic coordinates of an Earth-fixed position (m).
pub fn fixed_to_geodetic(r_fixed: &Vec3) -> Geodetic {
    WGS84.from_fixed(r_fixed)
}

/// WGS-84 geodetic coordinates of an Earth-fixed position (m) as sines and cosines.
pub fn fixed_to_geodetic_trig(r_fixed: &Vec3) -> GeodeticTrig {
    WGS84.trig_from_fixed(r_fixed)
}

/// Earth-fixed position (m) of WGS-84 geodetic coordinates.
pub fn geodetic_to_fixed(g: &Geodetic) -> Vec3 {
    WGS84.to_fixed(g)
}

/// Height above the WGS-84 ellipsoid (m) of an Earth-fixed position ([`fixed_to_geodetic`]'s,
/// without the angles' arctangents).
pub fn altitude_m(r_fixed: &Vec3) -> f64 {
    WGS84.normal(r_fixed).alt_m
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn known_points() {
        // Equator, prime meridian, on the surface; poles at the polar radius.
        let g = fixed_to_geodetic(&Vec3::new(6_378_137.0, 0.0, 0.0));
        assert_eq!((g.lat_rad, g.lon_rad), (0.0, 0.0));
        assert!(g.alt_m.abs() < 1e-9);
        let b = WGS84.b_m();
        assert!((b - 6_356_752.314_245_179).abs() < 1e-6);
        for s in [1.0, -1.0] {
            let g = fixed_to_geodetic(&Vec3::new(0.0, 0.0, s * (b + 1000.0)));
            assert_eq!(g.lat_rad, s * FRAC_PI_2);
            assert!((g.alt_m - 1000.0).abs() < 1e-9, "{}", g.alt_m);
        }
        // 90° E on the equator at 400 km.
        let g = fixed_to_geodetic(&Vec3::new(0.0, 6_778_137.0, 0.0));
        assert!((g.lon_rad - FRAC_PI_2).abs() < 1e-16 && g.lat_rad == 0.0);
        assert!((g.alt_m - 400_000.0).abs() < 1e-9);
    }

    #[test]
    fn round_trip_all_latitudes_and_altitudes() {
        let alts = [
            -1_000.0, 0.0, 1.0, 200e3, 400e3, 1_000e3, 5_000e3, 20_200e3, 35_786e3, 40_000e3,
        ];
        let mut worst_pos: f64 = 0.0;
        let mut worst_geo: f64 = 0.0;
        let n_lat = 721; // every 0.25°, including both poles exactly
        for i in 0..n_lat {
            let lat = if i == 0 {
                -FRAC_PI_2
            } else if i == n_lat - 1 {
                FRAC_PI_2
            } else {
                -FRAC_PI_2 + i as f64 * (std::f64::consts::PI / (n_lat - 1) as f64)
            };
            // Also probe a hair away from the poles and the equator.
            for lat in [lat, lat - 1e-9 * lat.signum(), lat * 1e-12] {
                for (k, &alt) in alts.iter().enumerate() {
                    let lon = -3.0 + 0.61 * k as f64;
                    let g = Geodetic {
                        lat_rad: lat,
                        lon_rad: lon,
                        alt_m: alt,
                    };
                    let r = geodetic_to_fixed(&g);
                    let back = fixed_to_geodetic(&r);
                    let r2 = geodetic_to_fixed(&back);
                    worst_pos = worst_pos.max((r2 - r).norm());
                    // Geodetic differences expressed in metres.
                    let rn = r.norm();
                    let dlat = (back.lat_rad - lat).abs() * rn;
                    let dalt = (back.alt_m - alt).abs();
                    let dlon = if lat.abs() < FRAC_PI_2 {
                        let d = (back.lon_rad - lon).rem_euclid(std::f64::consts::TAU);
                        d.min(std::f64::consts::TAU - d) * rn * lat.cos()
                    } else {
                        0.0
                    };
                    worst_geo = worst_geo.max(dlat).max(dalt).max(dlon);
                }
            }
        }
        eprintln!("geodetic round trip: max position {worst_pos:.3e} m, max lat/lon/alt {worst_geo:.3e} m");
        assert!(worst_pos < 1e-6, "{worst_pos:e}");
        assert!(worst_geo < 1e-6, "{worst_geo:e}");
    }

    /// The sines and cosines are those of the angles (to their rounding), the height is the
    /// same number, and the latitude recovered from them is the angle's: over every latitude
    /// (poles and equator exactly), longitudes all round and heights from −1 km to 40 000 km,
    /// and on the polar axis.
    #[test]
    fn trig_form_is_the_angles_sines_and_cosines() {
        let mut worst: f64 = 0.0;
        for i in 0..=360 {
            let lat = -FRAC_PI_2 + i as f64 * (std::f64::consts::PI / 360.0);
            for (k, alt) in [-1e3, 0.0, 400e3, 5_000e3, 40_000e3]
                .into_iter()
                .enumerate()
            {
                let lon = -3.1 + 1.37 * (i * 5 + k) as f64 % 6.2;
                let r = geodetic_to_fixed(&Geodetic {
                    lat_rad: lat,
                    lon_rad: lon,
                    alt_m: alt,
                });
                let (g, t) = (fixed_to_geodetic(&r), fixed_to_geodetic_trig(&r));
                assert_eq!(g.alt_m.to_bits(), t.alt_m.to_bits(), "{r:?}");
                let (sl, cl) = g.lat_rad.sin_cos();
                let (so, co) = g.lon_rad.sin_cos();
                for d in [
                    t.sin_lat - sl,
                    t.cos_lat - cl,
                    t.sin_lon - so,
                    t.cos_lon - co,
                ] {
                    worst = worst.max(d.abs());
                }
                assert!(
                    (t.lat_rad() - g.lat_rad).abs() <= 2.0 * f64::EPSILON,
                    "{r:?}"
                );
            }
        }
        eprintln!("geodetic sines and cosines: worst {worst:.2e}");
        assert!(worst <= 2.0 * f64::EPSILON, "{worst:e}");
        let pole = fixed_to_geodetic_trig(&Vec3::new(0.0, 0.0, -7e6));
        assert_eq!((pole.sin_lat, pole.cos_lat), (-1.0, 0.0));
        assert_eq!((pole.sin_lon, pole.cos_lon), (0.0, 1.0));
    }

    /// The single update against Bowring's iteration run to its fixed point (an independent
    /// loop here, up to 50 passes): the difference is round-off at every altitude.
    #[test]
    fn one_update_is_the_converged_iteration_to_round_off() {
        let e = WGS84;
        let (a, b, e2) = (e.a_m, e.b_m(), e.e2());
        let ep2 = e2 / (1.0 - e2);
        let converged = |r: &Vec3| {
            let p = (r.x * r.x + r.y * r.y).sqrt();
            let (mut beta, mut phi) = ((a * r.z).atan2(b * p), 0.0);
            for _ in 0..50 {
                phi = (r.z + ep2 * b * beta.sin().powi(3)).atan2(p - e2 * a * beta.cos().powi(3));
                let next = ((1.0 - e.f) * phi.tan()).atan();
                if next == beta {
                    break;
                }
                beta = next;
            }
            let alt = p * phi.cos() + r.z * phi.sin() - a * (1.0 - e2 * phi.sin().powi(2)).sqrt();
            (phi, alt)
        };
        let mut rng = crate::math::TestRng::new(0xA076_1D64_78BD_642F);
        let (mut worst_lat, mut worst_alt) = (0.0f64, 0.0f64);
        for alt in [
            -1e3, 0.0, 200e3, 400e3, 1_000e3, 5_000e3, 20_200e3, 35_786e3, 40_000e3,
        ] {
            for _ in 0..2_000 {
                let g = Geodetic {
                    lat_rad: (rng.uniform() - 0.5) * 3.1,
                    lon_rad: (rng.uniform() - 0.5) * 6.2,
                    alt_m: alt,
                };
                let r = geodetic_to_fixed(&g);
                let (phi, h) = converged(&r);
                let ours = fixed_to_geodetic(&r);
                worst_lat = worst_lat.max((ours.lat_rad - phi).abs());
                worst_alt = worst_alt.max((ours.alt_m - h).abs() / r.norm());
            }
        }
        eprintln!(
            "one update vs converged: latitude {worst_lat:.2e} rad, height {worst_alt:.2e} of |r|"
        );
        assert!(worst_lat < 1e-15, "latitude {worst_lat:e} rad");
        assert!(worst_alt < 1e-15, "height {worst_alt:e} of |r|");
    }

    #[test]
    fn altitude_helper() {
        let r = geodetic_to_fixed(&Geodetic {
            lat_rad: 0.7,
            lon_rad: 2.0,
            alt_m: 350e3,
        });
        assert!((altitude_m(&r) - 350e3).abs() < 1e-7);
    }
}
