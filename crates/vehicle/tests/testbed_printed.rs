//! The scalar equations of docs/testbed.md against the implementation, and the
//! printed seed 002 eq. 3.23, 3.25, 3.27 against both: the derived closed forms
//! agree with `M q̈ + c` to rounding; the printed ones, read literally, do not.
#![allow(clippy::panic, clippy::unwrap_used, clippy::expect_used)]

use nalgebra::{Matrix3, Vector3};
use rotorlab_vehicle::testbed::dynamics::PartInertias;

/// Diagonal inertias `[I_xx, I_yy, I_zz]` of A, B, C.
struct Diag {
    a: [f64; 3],
    b: [f64; 3],
    c: [f64; 3],
}

impl Diag {
    fn parts(&self) -> PartInertias {
        let m = |d: [f64; 3]| Matrix3::from_diagonal(&Vector3::from(d));
        PartInertias {
            a: m(self.a),
            b: m(self.b),
            c: m(self.c),
        }
    }
}

/// The derived equations as written in docs/testbed.md (left-hand sides).
fn derived(i: &Diag, q: &Vector3<f64>, qd: &Vector3<f64>, qdd: &Vector3<f64>) -> Vector3<f64> {
    let (sf, cf) = q.x.sin_cos();
    let (st, ct) = q.y.sin_cos();
    let (pd, td, sd) = (qd.x, qd.y, qd.z);
    let (pdd, tdd, sdd) = (qdd.x, qdd.y, qdd.z);
    let [_, _, azz] = i.a;
    let [bxx, byy, bzz] = i.b;
    let [cxx, cyy, czz] = i.c;
    let d = cyy - czz;
    let c2f = cf * cf - sf * sf;
    let roll = cxx * pdd - cxx * st * sdd - (cxx + d * c2f) * ct * td * sd + d * sf * cf * td * td
        - d * sf * cf * ct * ct * sd * sd;
    let pitch = (byy + cyy * cf * cf + czz * sf * sf) * tdd
        + d * sf * cf * ct * sdd
        + (cxx + d * c2f) * ct * pd * sd
        - 2.0 * d * sf * cf * pd * td
        + (bzz - bxx - cxx + cyy * sf * sf + czz * cf * cf) * st * ct * sd * sd;
    let yaw = -cxx * st * pdd
        + d * sf * cf * ct * tdd
        + (azz + (bxx + cxx) * st * st + bzz * ct * ct + (cyy * sf * sf + czz * cf * cf) * ct * ct)
            * sdd
        - (cxx - d * c2f) * ct * pd * td
        + 2.0 * d * sf * cf * ct * ct * pd * sd
        + 2.0 * (bxx - bzz + cxx - cyy * sf * sf - czz * cf * cf) * st * ct * td * sd
        - d * sf * cf * st * td * td;
    Vector3::new(roll, pitch, yaw)
}

/// Seed 002 eq. 3.23, 3.25 and 3.27 as printed (the undotted φ of 3.27's
/// `(I_Cyy + I_Czz)` bracket read as φ̇, as eq. 4.9 prints it; `I_Cxx s² I_Azz`
/// read as `I_Cxx s²θ + I_Azz`); with `fix`, every correction of the table in
/// docs/testbed.md applied, term by term (`pick(printed, corrected)`).
fn printed(
    i: &Diag,
    q: &Vector3<f64>,
    qd: &Vector3<f64>,
    qdd: &Vector3<f64>,
    fix: bool,
) -> Vector3<f64> {
    let pick = |printed: f64, corrected: f64| if fix { corrected } else { printed };
    let (sf, cf) = q.x.sin_cos();
    let (st, ct) = q.y.sin_cos();
    let (pd, td, sd) = (qd.x, qd.y, qd.z);
    let (pdd, tdd, sdd) = (qdd.x, qdd.y, qdd.z);
    let [_, _, azz] = i.a;
    let [bxx, byy, bzz] = i.b;
    let [cxx, cyy, czz] = i.c;
    let c2f = cf * cf - sf * sf;
    let s2t = (2.0 * q.y).sin();
    let s2f = (2.0 * q.x).sin();
    // eq. 3.23
    let roll = pdd * cxx - sdd * st * cxx - td * sd * ct * cxx
        + pick(-1.0, 1.0) * (czz - cyy) * (sf * cf) * (sd * sd * ct * ct - td * td)
        + pick(czz * ct - cxx * st, (czz - cyy) * ct) * (td * sd * c2f);
    // eq. 3.25
    let pitch = pick(pdd, sdd) * cf * sf * ct * (cyy - czz)
        + tdd * (cyy * cf * cf + czz * sf * sf + byy)
        + (cyy - czz)
            * (sd * (ct * pd * c2f - td * cf * sf * st) - 2.0 * td * pd * sf * cf
                + td * sd * cf * sf * st)
        + cxx * pd * sd * ct
        + sd * sd * st * ct * (bzz - bxx - cxx)
        + (cyy * sf * sf + czz * cf * cf) * (sd * sd * ct * st);
    // eq. 3.27
    let yaw = -pdd * cxx * st
        + tdd * cf * sf * ct * pick(cyy + czz, cyy - czz)
        + sdd
            * (cxx * st * st
                + azz
                + bxx * st * st
                + bzz * ct * ct
                + cyy * sf * sf * ct * ct
                + czz * cf * cf * ct * ct)
        + pick(cyy + czz, cyy - czz)
            * (td * (pd * cf * cf * ct - pd * sf * sf * ct - td * cf * sf * st))
        + (cyy - czz) * pick(sd * q.x * s2t * ct * ct, sd * pd * s2f * ct * ct)
        - pick(td, td * sd) * s2t * (cyy * sf * sf + czz * cf * cf)
        + pick(pd * td, td * sd) * s2t * (cxx + bxx + pick(bzz, -bzz))
        - cxx * pd * td * ct;
    Vector3::new(roll, pitch, yaw)
}

/// Inertias of the shipped IRIS+ testbed: I_A, I_B by eq. 3.8 from
/// vehicles/iris-plus-testbed.toml, I_C seed 002 Table 3.3.
fn shipped() -> Diag {
    let t = rotorlab_vehicle::GimbalTestbed::builtin("iris-plus-testbed").unwrap();
    let p = t.inertias();
    let d = |m: &Matrix3<f64>| [m[(0, 0)], m[(1, 1)], m[(2, 2)]];
    Diag {
        a: d(&p.a),
        b: d(&p.b),
        c: d(&p.c),
    }
}

/// A grid of generic states (no angle a multiple of π/4, all rates non-zero).
fn states() -> Vec<(Vector3<f64>, Vector3<f64>, Vector3<f64>)> {
    let mut out = Vec::new();
    for k in 0..27 {
        let a = |j: usize| -1.1 + 0.37 * ((k / 3usize.pow(j as u32)) % 3) as f64 + 0.05 * j as f64;
        let q = Vector3::new(a(0), a(1), 0.3 * a(2));
        out.push((
            q,
            Vector3::new(1.3, -0.8, 2.1) * a(1),
            Vector3::new(-4.0, 2.5, 3.0),
        ));
    }
    out
}

/// The closed forms of docs/testbed.md are the implementation's `M q̈ + c`:
/// tolerance 1e-12 (1 + |M q̈ + c|) (rounding only) over 27 states, for the shipped
/// inertias and a second, unrelated diagonal set.
#[test]
fn documented_closed_forms_equal_the_implementation() {
    let other = Diag {
        a: [0.3, 0.4, 0.9],
        b: [0.15, 0.5, 0.6],
        c: [0.03, 0.05, 0.07],
    };
    for i in [shipped(), other] {
        let p = i.parts();
        for (q, qd, qdd) in states() {
            let imp = p.mass_matrix(&q) * qdd + p.coriolis(&q, &qd);
            let doc = derived(&i, &q, &qd, &qdd);
            assert!(
                (imp - doc).norm() < 1e-12 * (1.0 + imp.norm()),
                "{imp} vs {doc}"
            );
        }
    }
}

/// The printed equations, read literally, are not the Lagrangian's: on the
/// shipped inertias every one of eq. 3.23, 3.25, 3.27 differs from `M q̈ + c`
/// by more than 5 % of its size at some generic state (the differences listed in
/// docs/testbed.md; 3.25 only through its φ̈ for ψ̈, so a state with ψ̈ ≠ φ̈
/// shows it).
#[test]
fn printed_equations_differ_from_the_lagrangian() {
    let i = shipped();
    let p = i.parts();
    let mut worst = [0.0f64; 3];
    for (q, qd, qdd) in states() {
        let imp = p.mass_matrix(&q) * qdd + p.coriolis(&q, &qd);
        let pr = printed(&i, &q, &qd, &qdd, false);
        for k in 0..3 {
            worst[k] = worst[k].max((pr[k] - imp[k]).abs() / imp[k].abs().max(1e-3));
        }
    }
    for (k, name) in ["eq. 3.23 (roll)", "eq. 3.25 (pitch)", "eq. 3.27 (yaw)"]
        .iter()
        .enumerate()
    {
        assert!(
            worst[k] > 0.05,
            "{name}: largest relative difference {}",
            worst[k]
        );
    }
}

/// The printed equations with the corrections of docs/testbed.md applied, and
/// nothing else changed, are the Lagrangian's: tolerance 1e-12 (1 + |M q̈ + c|)
/// (rounding) over 27 states, so the table of differences is complete. (In
/// eq. 3.25 the two θ̇ψ̇ cφsφsθ terms cancel, as they must.)
#[test]
fn printed_equations_with_the_documented_corrections_are_right() {
    let i = shipped();
    let p = i.parts();
    for (q, qd, qdd) in states() {
        let imp = p.mass_matrix(&q) * qdd + p.coriolis(&q, &qd);
        let fixed = printed(&i, &q, &qd, &qdd, true);
        assert!(
            (fixed - imp).norm() < 1e-12 * (1.0 + imp.norm()),
            "{fixed} vs {imp}"
        );
    }
}
