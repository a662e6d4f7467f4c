//! Conformance of `wrap_ellipsoid` with OpenSim 4.6 (`WrapEllipsoid::wrapLine`).
//!
//! References, written by `tools/oracle/wrap_ellipsoid_cases.py` (tiny OpenSim models: an
//! ellipsoid on ground, a PathActuator per method between two free bodies):
//! `tests/reference/wrap/ellipsoid_cases.json` (seeded ellipsoid poses, ARMS/MoBL dimensions,
//! all quadrants, seeded point placements) and `tests/reference/wrap/ellipsoid_models.json`
//! (segments of the real ARMS and MoBL muscles near their ellipsoids, at seeded poses). For each case OpenSim gives the total
//! path length L and, when it wrapped, the two PathWrapPoints (converted to the ellipsoid
//! frame) and the stored surface length.
//!
//! Checked per case:
//! * wrap / no wrap agrees;
//! * total length |p1 − r1| + s + |r2 − p2| (or |p1 − p2|) against L;
//! * the tangent points r1, r2 against OpenSim's;
//! * where OpenSim's length is NaN (with a quadrant, the far-side polyline's rays can miss the
//!   surface), ours must be NaN too, with matching tangent points (column "NaN").
//!
//! Tolerances and why: the port repeats OpenSim's steps and floating-point order, so most
//! cases agree to rounding (≈1e-15 m). The 4×4 inverse inside the tangent solve is not
//! LAPACK's, so a step-acceptance comparison or the Σe² ≤ 1e-8 stopping test can fall the
//! other way in rare cases; one extra/missing damped step moves a tangent point by at most
//! ~1e-6 (scaled) while the length, being stationary at tangency, moves far less. Hence:
//! length ≤ 1e-7 m and tangent points ≤ 1e-5 m for every case (stated per case in
//! `tolerances`), and the printed table shows the measured worst errors.

use handsim_path::wrap::ellipsoid::wrap_ellipsoid;
use handsim_path::wrap::{Quadrant, WrapMethod, WrapOutcome};
use nalgebra::Vector3;
use std::collections::BTreeMap;

/// Allowed |L_rust − L_opensim|, m.
const LENGTH_TOL: f64 = 1e-7;
/// Allowed |r_rust − r_opensim| for each tangent point, m.
const POINT_TOL: f64 = 1e-5;

// --- a minimal JSON reader (the reference file is plain objects, arrays, numbers, strings,
// booleans and Python's NaN; no escapes beyond \" and \\) ---

#[derive(Debug, Clone)]
enum Json {
    Null,
    Bool(bool),
    Num(f64),
    Str(String),
    Arr(Vec<Json>),
    Obj(BTreeMap<String, Json>),
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
}

impl Parser<'_> {
    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }
    fn err(&self, what: &str) -> String {
        format!("JSON parse error at byte {}: {what}", self.i)
    }
    fn value(&mut self) -> Result<Json, String> {
        self.ws();
        match self.s.get(self.i).copied() {
            Some(b'{') => {
                self.i += 1;
                let mut m = BTreeMap::new();
                loop {
                    self.ws();
                    if self.s.get(self.i) == Some(&b'}') {
                        self.i += 1;
                        return Ok(Json::Obj(m));
                    }
                    let Json::Str(k) = self.value()? else {
                        return Err(self.err("expected key"));
                    };
                    self.ws();
                    if self.s.get(self.i) != Some(&b':') {
                        return Err(self.err("expected ':'"));
                    }
                    self.i += 1;
                    let v = self.value()?;
                    m.insert(k, v);
                    self.ws();
                    if self.s.get(self.i) == Some(&b',') {
                        self.i += 1;
                    }
                }
            }
            Some(b'[') => {
                self.i += 1;
                let mut v = Vec::new();
                loop {
                    self.ws();
                    if self.s.get(self.i) == Some(&b']') {
                        self.i += 1;
                        return Ok(Json::Arr(v));
                    }
                    v.push(self.value()?);
                    self.ws();
                    if self.s.get(self.i) == Some(&b',') {
                        self.i += 1;
                    }
                }
            }
            Some(b'"') => {
                self.i += 1;
                let mut out = Vec::new();
                while let Some(&c) = self.s.get(self.i) {
                    self.i += 1;
                    match c {
                        b'"' => {
                            return String::from_utf8(out)
                                .map(Json::Str)
                                .map_err(|e| e.to_string())
                        }
                        b'\\' => {
                            out.push(*self.s.get(self.i).ok_or_else(|| self.err("escape"))?);
                            self.i += 1;
                        }
                        _ => out.push(c),
                    }
                }
                Err(self.err("unterminated string"))
            }
            Some(b't') if self.s[self.i..].starts_with(b"true") => {
                self.i += 4;
                Ok(Json::Bool(true))
            }
            Some(b'f') if self.s[self.i..].starts_with(b"false") => {
                self.i += 5;
                Ok(Json::Bool(false))
            }
            Some(b'N') if self.s[self.i..].starts_with(b"NaN") => {
                self.i += 3;
                Ok(Json::Num(f64::NAN))
            }
            Some(b'n') if self.s[self.i..].starts_with(b"null") => {
                self.i += 4;
                Ok(Json::Null)
            }
            Some(_) => {
                let start = self.i;
                while self.i < self.s.len()
                    && matches!(
                        self.s[self.i],
                        b'0'..=b'9' | b'-' | b'+' | b'.' | b'e' | b'E'
                    )
                {
                    self.i += 1;
                }
                let t = std::str::from_utf8(&self.s[start..self.i]).map_err(|e| e.to_string())?;
                t.parse::<f64>()
                    .map(Json::Num)
                    .map_err(|_| self.err(&format!("bad number {t:?}")))
            }
            None => Err(self.err("unexpected end")),
        }
    }
}

impl Json {
    fn get(&self, k: &str) -> Option<&Json> {
        match self {
            Json::Obj(m) => m.get(k),
            _ => None,
        }
    }
    fn num(&self, k: &str) -> f64 {
        match self.get(k) {
            Some(Json::Num(x)) => *x,
            other => panic!("field {k}: expected number, got {other:?}"),
        }
    }
    fn text(&self, k: &str) -> &str {
        match self.get(k) {
            Some(Json::Str(s)) => s,
            other => panic!("field {k}: expected string, got {other:?}"),
        }
    }
    fn flag(&self, k: &str) -> bool {
        matches!(self.get(k), Some(Json::Bool(true)))
    }
    fn vec3(&self, k: &str) -> Vector3<f64> {
        match self.get(k) {
            Some(Json::Arr(a)) if a.len() == 3 => {
                let f = |j: &Json| match j {
                    Json::Num(x) => *x,
                    _ => panic!("field {k}: expected numbers"),
                };
                Vector3::new(f(&a[0]), f(&a[1]), f(&a[2]))
            }
            other => panic!("field {k}: expected 3-vector, got {other:?}"),
        }
    }
}

/// OpenSim's quadrant spellings (`WrapObject::extendFinalizeFromProperties`).
fn quadrant(s: &str) -> Quadrant {
    match s {
        "x" | "+x" | "X" | "+X" => Quadrant::Positive(0),
        "y" | "+y" | "Y" | "+Y" => Quadrant::Positive(1),
        "z" | "+z" | "Z" | "+Z" => Quadrant::Positive(2),
        "-x" | "-X" => Quadrant::Negative(0),
        "-y" | "-Y" => Quadrant::Negative(1),
        "-z" | "-Z" => Quadrant::Negative(2),
        "all" | "ALL" | "All" | "Unassigned" => Quadrant::All,
        other => panic!("unknown quadrant {other}"),
    }
}

fn method(s: &str) -> WrapMethod {
    match s {
        "hybrid" => WrapMethod::Hybrid,
        "midpoint" => WrapMethod::Midpoint,
        "axial" => WrapMethod::Axial,
        other => panic!("unknown method {other}"),
    }
}

/// The `cases` array of a reference file.
fn load_cases(path: &str) -> Vec<Json> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let doc = Parser {
        s: text.as_bytes(),
        i: 0,
    }
    .value()
    .unwrap_or_else(|e| panic!("{path}: {e}"));
    match doc {
        Json::Obj(mut m) => match m.remove("cases") {
            Some(Json::Arr(cases)) => cases,
            _ => panic!("{path}: no cases array"),
        },
        _ => panic!("{path}: not an object"),
    }
}

#[derive(Default)]
struct Worst {
    n: usize,
    wraps: usize,
    length: f64,
    point: f64,
    surface: f64,
    nan_both: usize,
}

/// Runs every case of a reference file, prints the worst errors per group (`group` names a
/// case's row in the table) and fails on any case out of tolerance.
fn check_cases(path: &str, min_cases: usize, group: impl Fn(&Json) -> (String, String)) {
    let cases = load_cases(path);
    assert!(
        cases.len() >= min_cases,
        "{path}: too few cases: {}",
        cases.len()
    );

    let mut table: BTreeMap<(String, String), Worst> = BTreeMap::new();
    let mut failures = Vec::new();
    for (idx, c) in cases.iter().enumerate() {
        let dims = c.vec3("dimensions");
        let (p1, p2) = (c.vec3("p1"), c.vec3("p2"));
        let out = wrap_ellipsoid(
            &dims,
            quadrant(c.text("quadrant")),
            method(c.text("method")),
            &p1,
            &p2,
        );
        let l_ref = c.num("length");
        let key = group(c);
        let w = table.entry(key).or_default();
        w.n += 1;
        let label = format!(
            "case {idx} ({} {} {} {})",
            c.text("config"),
            c.text("method"),
            c.text("quadrant"),
            c.text("kind")
        );
        match (&out, c.flag("wrapped")) {
            (WrapOutcome::Mandatory(r) | WrapOutcome::Wrapped(r), true) => {
                w.wraps += 1;
                let l = (p1 - r.r1).norm() + r.surface_length + (r.r2 - p2).norm();
                let el = (l - l_ref).abs();
                let ep = (r.r1 - c.vec3("r1"))
                    .norm()
                    .max((r.r2 - c.vec3("r2")).norm());
                let es = (r.surface_length - c.num("wrap_length")).abs();
                if l_ref.is_nan() && l.is_nan() && ep <= POINT_TOL {
                    // OpenSim's own NaN (far-side polyline rays missing the surface): the
                    // port reproduces it; counted, not compared.
                    w.nan_both += 1;
                    continue;
                }
                w.length = w.length.max(el);
                w.point = w.point.max(ep);
                w.surface = w.surface.max(es);
                if el.is_nan() || el > LENGTH_TOL || ep.is_nan() || ep > POINT_TOL {
                    failures.push(format!(
                        "{label}: length error {el:.3e} m, tangent point error {ep:.3e} m"
                    ));
                }
            }
            (WrapOutcome::NoWrap | WrapOutcome::InsideRadius, false) => {
                let el = ((p1 - p2).norm() - l_ref).abs();
                w.length = w.length.max(el);
                if el > LENGTH_TOL {
                    failures.push(format!("{label}: straight length error {el:.3e} m"));
                }
            }
            (o, wrapped) => failures.push(format!(
                "{label}: OpenSim wrapped = {wrapped}, we gave {}",
                match o {
                    WrapOutcome::InsideRadius => "InsideRadius",
                    WrapOutcome::NoWrap => "NoWrap",
                    WrapOutcome::Wrapped(_) => "Wrapped",
                    WrapOutcome::Mandatory(_) => "Mandatory",
                }
            )),
        }
    }

    println!("{path}:");
    println!(
        "{:<24} {:<9} {:>5} {:>5} {:>4} {:>11} {:>11} {:>11}",
        "group", "", "cases", "wraps", "NaN", "max|dL| m", "max|dr| m", "max|ds| m"
    );
    let mut overall = Worst::default();
    for ((m, q), w) in &table {
        println!(
            "{m:<24} {q:<9} {:>5} {:>5} {:>4} {:>11.3e} {:>11.3e} {:>11.3e}",
            w.n, w.wraps, w.nan_both, w.length, w.point, w.surface
        );
        overall.nan_both += w.nan_both;
        overall.n += w.n;
        overall.wraps += w.wraps;
        overall.length = overall.length.max(w.length);
        overall.point = overall.point.max(w.point);
        overall.surface = overall.surface.max(w.surface);
    }
    println!(
        "{:<34} {:>5} {:>5} {:>4} {:>11.3e} {:>11.3e} {:>11.3e}",
        "all",
        overall.n,
        overall.wraps,
        overall.nan_both,
        overall.length,
        overall.point,
        overall.surface
    );
    assert!(
        failures.is_empty(),
        "{} of {} cases out of tolerance (length {LENGTH_TOL} m, points {POINT_TOL} m):\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

/// Synthetic models: seeded ellipsoid poses, ARMS/MoBL-like dimensions, every quadrant and
/// method, seeded placements (`tests/reference/wrap/ellipsoid_cases.json`). The table is per
/// method and quadrant.
#[test]
fn wrap_ellipsoid_matches_opensim_4_6() {
    // HANDSIM_ELLIPSOID_CASES may name a larger sweep from the same script.
    let path = std::env::var("HANDSIM_ELLIPSOID_CASES").unwrap_or_else(|_| {
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../tests/reference/wrap/ellipsoid_cases.json"
        )
        .to_string()
    });
    check_cases(&path, 1000, |c| {
        (c.text("method").to_string(), c.text("quadrant").to_string())
    });
}

/// Realistic segments: the real ARMS and MoBL muscles' segments near their WrapEllipsoids at
/// seeded poses, each evaluated by OpenSim over a copy of that ellipsoid
/// (`tests/reference/wrap/ellipsoid_models.json`). The table is per model object and method.
#[test]
fn wrap_ellipsoid_matches_opensim_on_arms_and_mobl_segments() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/reference/wrap/ellipsoid_models.json"
    );
    check_cases(path, 1000, |c| {
        (c.text("config").to_string(), c.text("method").to_string())
    });
}
