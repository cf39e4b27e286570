//! From a [`ProblemFile`] to a [`Problem`], collecting every error.
//!
//! Each check names the item at fault by its path in the document and, where
//! it has one, its name; the caller attaches line and column. Checks that
//! need resolved references run on whatever did resolve, so one mistake does
//! not hide another.
//!
//! This module holds the entry points ([`parse`] for JSON text, [`validate`]
//! for a document) and the [`Checker`] every check reports to; the checks
//! themselves live in the submodules, in the order [`validate`] runs them.

mod items;
mod keys;
mod map;
mod names;
mod places;
mod precedence;
mod solver;
mod team;

use std::collections::BTreeMap;
use std::path::Path;

use serde_json::Value;

use self::names::Names;
use self::precedence::{Order, Pair};
use super::diagnostic::{Diagnostic, JsonPath, Report, Segment, Severity};
use super::file::{Entries, PROBLEM_FORMAT, ProblemFile};
use super::locate::locate;
use super::ranges::{self, out_of_range};
use super::{
    Map, Place, PointId, Problem, Robot, SpaceId, Species, Task, TaskId, TraitMatrix, Validated,
};
use crate::geometry::{Point, RingDefect, check_ring};

/// The hint of a number outside its range.
const RANGES_HELP: &str = "itags keeps numbers in ranges within which every time it computes stays finite and precise; see \"Ranges\" in docs/format.md";

/// Reads JSON text and validates it: syntax, format tag and shape errors
/// stop at the first; then unknown keys and every validation diagnostic,
/// each located in `text` and sorted errors first, then by position.
pub(super) fn parse(text: &str, base: Option<&Path>) -> Result<Validated, Report> {
    let fail = |d: Diagnostic| Report {
        diagnostics: vec![d],
    };
    let value: Value = serde_json::from_str(text).map_err(|e| fail(syntax_error(text, &e)))?;
    if let Some(d) = format_tag_problem(&value) {
        return Err(fail(located(d, text)));
    }

    let mut unknown_keys = Vec::new();
    let mut de = serde_json::Deserializer::from_str(text);
    let mut note = |p: serde_ignored::Path| unknown_keys.push(ignored_path(&p));
    let file: ProblemFile =
        serde_path_to_error::deserialize(serde_ignored::Deserializer::new(&mut de, &mut note))
            .map_err(|e| fail(json_error(error_path(e.path()), e.inner())))?;

    let mut diagnostics: Vec<Diagnostic> =
        unknown_keys.into_iter().map(keys::unknown_key).collect();
    let result = validate(&file, base);
    let (outcome, more) = match result {
        Ok((problem, warnings)) => (Some(problem), warnings),
        Err(report) => (None, report.diagnostics),
    };
    diagnostics.extend(more);
    let mut diagnostics: Vec<Diagnostic> =
        diagnostics.into_iter().map(|d| located(d, text)).collect();
    diagnostics.sort_by_key(|d| {
        (
            std::cmp::Reverse(d.severity),
            d.location.map(|l| (l.line, l.column)),
        )
    });
    let errors = diagnostics.iter().any(|d| d.severity == Severity::Error);
    match outcome {
        Some(problem) if !errors => Ok((problem, diagnostics)),
        _ => Err(Report { diagnostics }),
    }
}

fn located(mut d: Diagnostic, text: &str) -> Diagnostic {
    if d.location.is_none() {
        d.location = locate(text, &d.path);
    }
    d
}

/// A serde_json error as a diagnostic, its location split out of the message.
fn json_error(path: JsonPath, e: &serde_json::Error) -> Diagnostic {
    let full = e.to_string();
    let message = full
        .rfind(" at line ")
        .map_or(full.as_str(), |i| &full[..i])
        .to_string();
    let mut d = Diagnostic::error(path, message);
    if e.line() > 0 {
        // serde_json counts a position before a line's first character as
        // column 0; columns are counted from 1.
        d.location = Some(super::Location {
            line: e.line(),
            column: e.column().max(1),
        });
    }
    if e.is_syntax() || e.is_eof() {
        d = d.help("fix the JSON syntax at this line and column");
    }
    d
}

/// A document that is not JSON at all, as a diagnostic that says what a
/// problem file must be; a JSON syntax error as [`json_error`] gives it.
fn syntax_error(text: &str, e: &serde_json::Error) -> Diagnostic {
    const WHAT: &str = "a problem file is a JSON object, {\"format\": \"itags-problem/1\", ...} \
                        (see docs/format.md)";
    let start = text.trim_start();
    if start.is_empty() {
        return Diagnostic::error(JsonPath::root(), "the file is empty").help(WHAT);
    }
    let d = json_error(JsonPath::root(), e);
    if start.starts_with(['{', '[']) {
        return d;
    }
    Diagnostic {
        message: format!("not JSON ({})", d.message),
        ..d
    }
    .help(format!("{WHAT}; YAML, TOML and other formats are not read"))
}

fn error_path(p: &serde_path_to_error::Path) -> JsonPath {
    use serde_path_to_error::Segment as S;
    JsonPath(
        p.iter()
            .filter_map(|s| match s {
                S::Seq { index } => Some(Segment::Index(*index)),
                S::Map { key } => Some(Segment::Key(key.clone())),
                S::Enum { variant } => Some(Segment::Key(variant.clone())),
                S::Unknown => None,
            })
            .collect(),
    )
}

fn ignored_path(p: &serde_ignored::Path) -> JsonPath {
    use serde_ignored::Path as P;
    let mut out = match p {
        P::Root => return JsonPath::root(),
        P::Seq { parent, .. }
        | P::Map { parent, .. }
        | P::Some { parent }
        | P::NewtypeStruct { parent }
        | P::NewtypeVariant { parent } => ignored_path(parent),
    };
    match p {
        P::Seq { index, .. } => out.0.push(Segment::Index(*index)),
        P::Map { key, .. } => out.0.push(Segment::Key(key.clone())),
        _ => {}
    }
    out
}

/// What is wrong with the document's `format` tag, if anything.
fn format_tag_problem(value: &Value) -> Option<Diagnostic> {
    let Some(object) = value.as_object() else {
        return Some(
            Diagnostic::error(JsonPath::root(), "a problem file must be a JSON object").help(
                format!("start the file with {{\"format\": \"{PROBLEM_FORMAT}\", ..."),
            ),
        );
    };
    let path = JsonPath::root().key("format");
    match object.get("format") {
        None => Some(
            Diagnostic::error(JsonPath::root(), "missing key \"format\"")
                .help(format!("add \"format\": \"{PROBLEM_FORMAT}\"")),
        ),
        Some(Value::String(s)) if s == PROBLEM_FORMAT => None,
        Some(Value::String(s)) if s.starts_with("itags-solution/") => Some(
            Diagnostic::error(path, format!("\"{s}\" is a solution file, not a problem"))
                .help("pass the problem file; solutions are checked by `itags verify`"),
        ),
        Some(Value::String(s)) if s.starts_with("itags-problem/") => Some(
            Diagnostic::error(path, format!("unknown format version \"{s}\""))
                .help(format!("this build reads \"{PROBLEM_FORMAT}\"")),
        ),
        Some(other) => Some(
            Diagnostic::error(path, format!("unknown format {other}"))
                .help(format!("set \"format\": \"{PROBLEM_FORMAT}\"")),
        ),
    }
}

/// What every check reports to, and the tables they build together.
struct Checker<'a> {
    file: &'a ProblemFile,
    diags: Vec<Diagnostic>,
    traits: Names<'a>,
    spaces: Vec<String>,
    points: Vec<Point>,
    /// Each distinct point's id, by its coordinates' bits (-0 read as 0,
    /// which equals it): a search through `points` made validation
    /// quadratic in the robots and tasks.
    point_ids: std::collections::HashMap<(u64, u64), PointId>,
}

/// The document root, where every path starts.
fn root() -> JsonPath {
    JsonPath::root()
}

impl<'a> Checker<'a> {
    /// Checks the problem's format tag, name and trait names, and starts
    /// the checker with what they found.
    fn new(file: &'a ProblemFile) -> Checker<'a> {
        let mut diags = Vec::new();
        if file.format != PROBLEM_FORMAT {
            diags.push(
                Diagnostic::error(
                    root().key("format"),
                    format!("unknown format \"{}\"", file.format),
                )
                .help(format!("set \"format\": \"{PROBLEM_FORMAT}\"")),
            );
        }
        if file.name.trim().is_empty() {
            diags.push(
                Diagnostic::error(root().key("name"), "problem name is empty")
                    .help("name the problem"),
            );
        }
        let traits = Names::build(
            "trait",
            file.traits
                .iter()
                .enumerate()
                .map(|(i, t)| (root().key("traits").index(i), t.as_str())),
            &mut diags,
        );
        Checker {
            file,
            diags,
            traits,
            spaces: Vec::new(),
            points: Vec::new(),
            point_ids: std::collections::HashMap::new(),
        }
    }

    fn error(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    fn space(&mut self, name: &str) -> SpaceId {
        match self.spaces.iter().position(|s| s == name) {
            Some(i) => SpaceId::from(i),
            None => {
                self.spaces.push(name.to_string());
                SpaceId::from(self.spaces.len() - 1)
            }
        }
    }

    fn point_id(&mut self, p: Point) -> PointId {
        let key = ((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits());
        let points = &mut self.points;
        *self.point_ids.entry(key).or_insert_with(|| {
            points.push(p);
            PointId::from(points.len() - 1)
        })
    }

    /// A finite number that must be >= 0 (or > 0 when `positive`) and at
    /// most `max` (see [`ranges`](crate::problem::ranges)).
    fn number(
        &mut self,
        v: f64,
        path: JsonPath,
        item: &str,
        what: &str,
        (positive, max): (bool, f64),
    ) -> bool {
        self.in_range(v, path, item, what, (0.0, max), (positive, false))
    }

    /// A finite number in `range`; `positive`: 0 is out, `zero_ok`: 0 is
    /// in (see [`out_of_range`]).
    fn in_range(
        &mut self,
        v: f64,
        path: JsonPath,
        item: &str,
        what: &str,
        range: (f64, f64),
        (positive, zero_ok): (bool, bool),
    ) -> bool {
        match out_of_range(v, what, range, positive, zero_ok) {
            Some(msg) => {
                let mut d = Diagnostic::error(path, msg).item(item);
                if v.is_finite() && v > 0.0 && (v < range.0 || v > range.1) {
                    d = d.help(RANGES_HELP);
                }
                self.error(d);
                false
            }
            None => true,
        }
    }

    /// A trait map (species traits or task requirements) as a dense row.
    fn trait_row(&mut self, entries: &Entries<f64>, path: JsonPath, item: &str) -> Vec<f64> {
        let mut row = vec![0.0; self.traits.index.len().max(self.file.traits.len())];
        let mut seen = BTreeMap::new();
        for (k, (name, value)) in entries.0.iter().enumerate() {
            let at = path.member(k, name);
            if seen.insert(name.as_str(), k).is_some() {
                self.error(
                    Diagnostic::error(at.clone(), format!("trait \"{name}\" appears twice"))
                        .item(item)
                        .help("give each trait once"),
                );
                continue;
            }
            let Some(u) = self.traits.resolve(name, &at, item, &mut self.diags) else {
                continue;
            };
            if self.number(
                *value,
                at,
                item,
                &format!("trait \"{name}\""),
                (false, ranges::TRAIT),
            ) {
                row[u] = *value;
            }
        }
        row
    }

    fn polygon(&mut self, polygon: &[Point], path: JsonPath, item: &str) -> bool {
        if let Some(why) = polygon.iter().find_map(|&p| map::too_far(p)) {
            self.error(Diagnostic::error(path, why).item(item).help(RANGES_HELP));
            return false;
        }
        let message = match check_ring(polygon) {
            Ok(()) => return true,
            Err(RingDefect::TooFewPoints(n)) => {
                format!("polygon has {n} points; it needs at least 3")
            }
            Err(RingDefect::NotFinite(i)) => format!("polygon point {i} is not finite"),
            Err(RingDefect::RepeatedPoint { first, second }) => format!(
                "polygon repeats point {} at positions {first} and {second}",
                polygon[first]
            ),
            Err(RingDefect::SelfIntersection { first, second }) => {
                let n = polygon.len();
                format!(
                    "polygon intersects itself: edge {first} {}-{} meets edge {second} {}-{}",
                    polygon[first],
                    polygon[(first + 1) % n],
                    polygon[second],
                    polygon[(second + 1) % n]
                )
            }
            Err(RingDefect::ZeroArea) => "polygon has zero area (all points on a line)".to_string(),
            Err(RingDefect::TooSmall { area }) => format!(
                "polygon encloses only {area:.2e} square map units, at most 1e-9: too small or too thin to keep"
            ),
        };
        self.error(
            Diagnostic::error(path.key("polygon"), message)
                .item(item)
                .help("give a simple ring of at least 3 distinct points, not closed (do not repeat the first point), edges not crossing"),
        );
        false
    }
}

/// How diagnostics name an item: `robot "r1"`.
fn item_name(kind: &str, name: &str) -> String {
    format!("{kind} \"{name}\"")
}

/// Validates a document: every check, in a fixed order, each on whatever
/// the earlier ones resolved. Diagnostics come in the order found.
pub(super) fn validate(file: &ProblemFile, base: Option<&Path>) -> Result<Validated, Report> {
    let mut c = Checker::new(file);

    // Species first: their spaces are numbered before obstacles' and regions'.
    let (species, species_names) = items::all_species(&mut c);
    let map::MapOutcome {
        map,
        checkable: polygons,
        places: map_places,
        grid,
    } = map::map(&mut c, &file.map, base);
    let bounds = polygons.as_ref().map(|p| p.bounds);

    // Places, then every point that refers to them.
    // The problem's own places, then those of the map file it does not
    // redefine.
    let map_places = places::map_places_kept(file, map_places);
    let sites = places::places(&mut c, &map_places, bounds);
    let robots = items::robots(&mut c, &species_names, &sites);
    let (tasks, task_names) = items::tasks(&mut c, &sites);

    let order = precedence::order(&mut c, &task_names);
    if let Some(s) = &file.solver {
        solver::solver(&mut c, s);
    }

    team::team_checks(
        &mut c,
        &species,
        &robots,
        &tasks,
        (polygons.as_ref(), grid.as_ref()),
    );

    let errors = c.diags.iter().any(Diagnostic::is_error);
    let Checker {
        diags,
        spaces,
        points,
        ..
    } = c;
    if errors {
        return Err(Report { diagnostics: diags });
    }
    let parts = Parts {
        spaces,
        points,
        species,
        robots,
        tasks,
        places: sites.places,
        map,
        order,
    };
    Ok((assemble(file, parts), diags))
}

/// What validation resolved, for [`assemble`].
struct Parts {
    spaces: Vec<String>,
    points: Vec<Point>,
    species: Vec<Option<Species>>,
    robots: Vec<Option<Robot>>,
    tasks: Vec<Option<Task>>,
    places: Vec<Place>,
    map: Option<Map>,
    order: Order,
}

/// The problem, once validation found no errors.
fn assemble(file: &ProblemFile, parts: Parts) -> Problem {
    let Parts {
        spaces,
        points,
        species,
        robots,
        tasks,
        places,
        map,
        order,
    } = parts;
    // No errors: every Option below resolved.
    let species: Vec<Species> = species.into_iter().flatten().collect();
    let robots: Vec<Robot> = robots.into_iter().flatten().collect();
    let tasks: Vec<Task> = tasks.into_iter().flatten().collect();
    let u = file.traits.len();
    let mut robot_traits = TraitMatrix::new(robots.len(), u);
    for (i, r) in robots.iter().enumerate() {
        robot_traits
            .row_mut(i)
            .copy_from_slice(&species[r.species.index()].traits);
    }
    let mut desired_traits = TraitMatrix::new(tasks.len(), u);
    for (i, t) in tasks.iter().enumerate() {
        desired_traits.row_mut(i).copy_from_slice(&t.requires);
    }
    let pairs = |v: Vec<Pair>| -> Vec<(TaskId, TaskId)> {
        let mut out: Vec<(TaskId, TaskId)> = Vec::new();
        let mut seen = std::collections::HashSet::new();
        for (a, b) in v {
            let pair = (TaskId::from(a.unwrap()), TaskId::from(b.unwrap()));
            if seen.insert(pair) {
                out.push(pair);
            }
        }
        out
    };
    Problem {
        name: file.name.clone(),
        description: file.description.clone(),
        traits: file.traits.clone(),
        spaces,
        species,
        robots,
        tasks,
        places,
        points,
        map: map.expect("map resolved when there are no errors"),
        network: order
            .network
            .expect("network built when there are no errors"),
        precedence: pairs(order.precedence),
        mutex: pairs(order.mutex),
        robot_traits,
        desired_traits,
        solver: file.solver.clone().unwrap_or_default(),
    }
}
