//! From a [`ProblemFile`] to a [`Problem`], collecting every error.
//!
//! Each check names the item at fault by its path in the document and, where
//! it has one, its name; the caller attaches line and column. Checks that
//! need resolved references run on whatever did resolve, so one mistake does
//! not hide another.

use std::collections::BTreeMap;
use std::path::Path;

use serde_json::Value;

use super::diagnostic::{closest, Diagnostic, JsonPath, Report, Segment};
use super::file::{
    Entries, MapObject, MapSpec, PointSpec, ProblemFile, RegionSpec, SolverSpec, SpeciesSpec,
    PROBLEM_FORMAT,
};
use super::locate::locate;
use super::{
    Blocked, Map, MapFileFormat, Obstacle, Place, PlaceId, PointId, PolygonMap, Problem, Region,
    Robot, Site, SpaceId, Species, SpeciesId, Task, TaskId, TaskNetwork, TraitMatrix, Validated,
};
use crate::geometry::{check_ring, Point, Rect, RingDefect};

/// Relative tolerance when comparing trait sums with requirements.
pub const TRAIT_TOLERANCE: f64 = 1e-9;

/// Algorithms a problem's `solver` options may name.
pub const ALGORITHMS: &[&str] = &["itags", "sequential", "cfla", "cfla2", "ccf"];
/// Motion planners a problem's `solver` options may name.
pub const PLANNERS: &[&str] = &["lazy-prm", "visibility", "straight"];

pub(super) fn parse(text: &str, base: Option<&Path>) -> Result<Validated, Report> {
    let fail = |d: Diagnostic| Report {
        diagnostics: vec![d],
    };
    let value: Value =
        serde_json::from_str(text).map_err(|e| fail(json_error(JsonPath::root(), &e)))?;
    if let Some(d) = format_tag_problem(&value) {
        return Err(fail(located(d, text)));
    }

    let mut unknown_keys = Vec::new();
    let mut de = serde_json::Deserializer::from_str(text);
    let mut note = |p: serde_ignored::Path| unknown_keys.push(ignored_path(&p));
    let file: ProblemFile =
        serde_path_to_error::deserialize(serde_ignored::Deserializer::new(&mut de, &mut note))
            .map_err(|e| fail(json_error(error_path(e.path()), e.inner())))?;

    let mut diagnostics: Vec<Diagnostic> = unknown_keys
        .into_iter()
        .map(|path| {
            let key = match path.0.last() {
                Some(Segment::Key(k)) => k.clone(),
                _ => String::new(),
            };
            Diagnostic::warning(path, format!("unknown key \"{key}\" is ignored"))
                .help("check the spelling against docs/format.md")
        })
        .collect();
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
    match outcome {
        Some(problem) => Ok((problem, diagnostics)),
        None => Err(Report { diagnostics }),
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
        d.location = Some(super::Location {
            line: e.line(),
            column: e.column(),
        });
    }
    if e.is_syntax() || e.is_eof() {
        d = d.help("fix the JSON syntax at this line and column");
    }
    d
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

/// Name-to-index table of one kind of item, reporting empty and repeated
/// names as it is built.
struct Names<'a> {
    kind: &'static str,
    plural: &'static str,
    index: BTreeMap<&'a str, usize>,
}

impl<'a> Names<'a> {
    fn build(
        kind: &'static str,
        names: impl IntoIterator<Item = (JsonPath, &'a str)>,
        diags: &mut Vec<Diagnostic>,
    ) -> Names<'a> {
        let mut index = BTreeMap::new();
        for (i, (path, name)) in names.into_iter().enumerate() {
            if name.trim().is_empty() {
                diags.push(
                    Diagnostic::error(path, format!("{kind} name is empty"))
                        .help(format!("give every {kind} a unique, non-empty name")),
                );
            } else if index.contains_key(name) {
                diags.push(
                    Diagnostic::error(path, format!("duplicate {kind} name \"{name}\""))
                        .item(format!("{kind} \"{name}\""))
                        .help(format!("{kind} names must be unique; rename one of them")),
                );
            } else {
                index.insert(name, i);
            }
        }
        let plural = match kind {
            "species" => "species",
            "trait" => "traits",
            "place" => "places",
            "robot" => "robots",
            "task" => "tasks",
            "obstacle" => "obstacles",
            _ => "regions",
        };
        Names {
            kind,
            plural,
            index,
        }
    }

    fn get(&self, name: &str) -> Option<usize> {
        self.index.get(name).copied()
    }

    /// Resolves a reference, reporting an unknown name with a suggestion.
    fn resolve(
        &self,
        name: &str,
        path: &JsonPath,
        item: &str,
        diags: &mut Vec<Diagnostic>,
    ) -> Option<usize> {
        if let Some(i) = self.get(name) {
            return Some(i);
        }
        let mut help = match closest(name, self.index.keys().copied()) {
            Some(c) => format!("did you mean \"{c}\"? "),
            None => String::new(),
        };
        if self.index.is_empty() {
            help.push_str(&format!("no {} is defined", self.kind));
        } else {
            let known: Vec<&str> = self.index.keys().copied().take(12).collect();
            help.push_str(&format!("known {}: {}", self.plural, known.join(", ")));
            if self.index.len() > 12 {
                help.push_str(", ...");
            }
        }
        diags.push(
            Diagnostic::error(path.clone(), format!("unknown {} \"{name}\"", self.kind))
                .item(item)
                .help(help),
        );
        None
    }
}

struct Checker<'a> {
    file: &'a ProblemFile,
    diags: Vec<Diagnostic>,
    traits: Names<'a>,
    spaces: Vec<String>,
    points: Vec<Point>,
}

fn root() -> JsonPath {
    JsonPath::root()
}

impl<'a> Checker<'a> {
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
        match self.points.iter().position(|&q| q == p) {
            Some(i) => PointId::from(i),
            None => {
                self.points.push(p);
                PointId::from(self.points.len() - 1)
            }
        }
    }

    /// A finite number that must be >= 0 (or > 0 when `positive`).
    fn number(&mut self, v: f64, path: JsonPath, item: &str, what: &str, positive: bool) -> bool {
        let bad = if !v.is_finite() {
            Some(format!("{what} is not a finite number"))
        } else if positive && v <= 0.0 {
            Some(format!("{what} is {v}; it must be greater than 0"))
        } else if v < 0.0 {
            Some(format!("{what} is {v}; it must not be negative"))
        } else {
            None
        };
        match bad {
            Some(msg) => {
                self.error(Diagnostic::error(path, msg).item(item));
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
            if self.number(*value, at, item, &format!("trait \"{name}\""), false) {
                row[u] = *value;
            }
        }
        row
    }

    fn polygon(&mut self, polygon: &[Point], path: JsonPath, item: &str) -> bool {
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
        };
        self.error(
            Diagnostic::error(path.key("polygon"), message)
                .item(item)
                .help("give a simple ring of at least 3 distinct points, not closed (do not repeat the first point), edges not crossing"),
        );
        false
    }
}

fn item_name(kind: &str, name: &str) -> String {
    format!("{kind} \"{name}\"")
}

pub(super) fn validate(file: &ProblemFile, base: Option<&Path>) -> Result<Validated, Report> {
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
            Diagnostic::error(root().key("name"), "problem name is empty").help("name the problem"),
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
    let mut c = Checker {
        file,
        diags,
        traits,
        spaces: Vec::new(),
        points: Vec::new(),
    };

    // Species first: their spaces are numbered before obstacles' and regions'.
    let species: Vec<Option<Species>> = file
        .species
        .iter()
        .enumerate()
        .map(|(i, s)| species(&mut c, s, root().key("species").index(i)))
        .collect();
    let species_names = Names::build(
        "species",
        file.species
            .iter()
            .enumerate()
            .map(|(i, s)| (root().key("species").index(i).key("name"), s.name.as_str())),
        &mut c.diags,
    );
    let (map, polygons, map_places) = map(&mut c, &file.map, base);
    let bounds = polygons.as_ref().map(|p| p.bounds);

    // Places, then every point that refers to them.
    // The problem's own places, then those of the map file it does not
    // redefine.
    let map_places: Vec<(String, Point)> = map_places
        .into_iter()
        .filter(|(n, _)| !file.places.0.iter().any(|(m, _)| m == n))
        .collect();
    let all_places: Vec<(JsonPath, &str, Point, bool)> = file
        .places
        .0
        .iter()
        .enumerate()
        .map(|(i, (n, p))| (root().key("places").member(i, n), n.as_str(), *p, false))
        .chain(
            map_places
                .iter()
                .map(|(n, p)| (root().key("map").key("file"), n.as_str(), *p, true)),
        )
        .collect();
    let place_names = Names::build(
        "place",
        all_places.iter().map(|(path, n, _, _)| (path.clone(), *n)),
        &mut c.diags,
    );
    let mut places = Vec::new();
    for (i, (path, name, p, from_map)) in all_places.iter().enumerate() {
        let item = item_name("place", name);
        if check_point(&mut c, *p, bounds, path, &item) && place_names.get(name) == Some(i) {
            let point = c.point_id(*p);
            places.push(Place {
                name: name.to_string(),
                point,
                from_map: *from_map,
            });
        }
    }
    let place_ok = places.len() == all_places.len();
    let resolve_site =
        |c: &mut Checker, spec: &PointSpec, path: JsonPath, item: &str| -> Option<Site> {
            match spec {
                PointSpec::At(p) => check_point(c, *p, bounds, &path, item).then(|| Site {
                    point: c.point_id(*p),
                    place: None,
                }),
                PointSpec::Place(name) => {
                    let i = place_names.resolve(name, &path, item, &mut c.diags)?;
                    if !place_ok {
                        return None;
                    }
                    Some(Site {
                        point: places[i].point,
                        place: Some(PlaceId::from(i)),
                    })
                }
            }
        };

    let robot_names = Names::build(
        "robot",
        file.robots
            .iter()
            .enumerate()
            .map(|(i, r)| (root().key("robots").index(i).key("name"), r.name.as_str())),
        &mut c.diags,
    );
    let mut robots: Vec<Option<Robot>> = Vec::new();
    for (i, r) in file.robots.iter().enumerate() {
        let path = root().key("robots").index(i);
        let item = item_name("robot", &r.name);
        let sp = species_names.resolve(&r.species, &path.key("species"), &item, &mut c.diags);
        let at = resolve_site(&mut c, &r.at, path.key("at"), &item);
        robots.push(match (sp, at) {
            (Some(s), Some(at)) if robot_names.get(&r.name) == Some(i) => Some(Robot {
                name: r.name.clone(),
                species: SpeciesId::from(s),
                at,
            }),
            _ => None,
        });
    }

    let task_names = Names::build(
        "task",
        file.tasks
            .iter()
            .enumerate()
            .map(|(i, t)| (root().key("tasks").index(i).key("name"), t.name.as_str())),
        &mut c.diags,
    );
    let mut tasks: Vec<Option<Task>> = Vec::new();
    for (i, t) in file.tasks.iter().enumerate() {
        let path = root().key("tasks").index(i);
        let item = item_name("task", &t.name);
        let requires = c.trait_row(&t.requires, path.key("requires"), &item);
        let duration_ok = c.number(t.duration, path.key("duration"), &item, "duration", false);
        let from = resolve_site(&mut c, &t.from, path.key("from"), &item);
        let to = match &t.to {
            Some(spec) => resolve_site(&mut c, spec, path.key("to"), &item),
            None => from,
        };
        tasks.push(match (from, to) {
            (Some(from), Some(to)) if duration_ok && task_names.get(&t.name) == Some(i) => {
                Some(Task {
                    name: t.name.clone(),
                    requires,
                    duration: t.duration,
                    from,
                    to,
                    to_given: t.to.is_some(),
                })
            }
            _ => None,
        });
    }

    let precedence = task_pairs(&mut c, &task_names, "precedence");
    let mutex = task_pairs(&mut c, &task_names, "mutex");
    let network = precedence_network(&mut c, &precedence, file.tasks.len());
    if let Some(net) = &network {
        for (k, &(a, b)) in mutex.iter().enumerate() {
            if let (Some(a), Some(b)) = (a, b) {
                if a != b && net.ordered(a, b) {
                    let (first, second) = if net.precedes(a, b) { (a, b) } else { (b, a) };
                    c.diags.push(
                        Diagnostic::warning(
                            root().key("mutex").index(k),
                            format!(
                                "mutex [\"{}\", \"{}\"] is implied: precedence already orders \"{}\" before \"{}\"",
                                file.tasks[a].name, file.tasks[b].name, file.tasks[first].name, file.tasks[second].name
                            ),
                        )
                        .help("remove this mutex pair"),
                    );
                }
            }
        }
    }
    if let Some(s) = &file.solver {
        solver(&mut c, s);
    }

    team_checks(&mut c, &species, &robots, &tasks, polygons.as_ref());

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
    let pairs = |v: Vec<(Option<usize>, Option<usize>)>| -> Vec<(TaskId, TaskId)> {
        let mut out: Vec<(TaskId, TaskId)> = Vec::new();
        for (a, b) in v {
            let pair = (TaskId::from(a.unwrap()), TaskId::from(b.unwrap()));
            if !out.contains(&pair) {
                out.push(pair);
            }
        }
        out
    };
    let problem = Problem {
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
        network: network.expect("network built when there are no errors"),
        precedence: pairs(precedence),
        mutex: pairs(mutex),
        robot_traits,
        desired_traits,
        solver: file.solver.clone().unwrap_or_default(),
    };
    Ok((problem, diags))
}

fn species(c: &mut Checker, s: &SpeciesSpec, path: JsonPath) -> Option<Species> {
    let item = item_name("species", &s.name);
    let traits = c.trait_row(&s.traits, path.key("traits"), &item);
    let speed_ok = c.number(s.speed, path.key("speed"), &item, "speed", true);
    let radius_ok = c.number(s.radius, path.key("radius"), &item, "radius", false);
    if s.space.trim().is_empty() {
        c.error(
            Diagnostic::error(path.key("space"), "space is empty")
                .item(&item)
                .help("name the space this species moves in, e.g. \"ground\" or \"air\""),
        );
        return None;
    }
    let space = c.space(&s.space);
    // Kept even with a bad speed or radius (already reported), so that checks
    // of the team's traits still count this species; the problem is not built.
    Some(Species {
        name: s.name.clone(),
        traits,
        speed: if speed_ok { s.speed } else { 1.0 },
        radius: if radius_ok { s.radius } else { 0.0 },
        space,
    })
}

/// Checks a point is finite and, when the map has bounds, inside them.
fn check_point(
    c: &mut Checker,
    p: Point,
    bounds: Option<Rect>,
    path: &JsonPath,
    item: &str,
) -> bool {
    if !p.is_finite() {
        c.error(Diagnostic::error(path.clone(), "point is not finite").item(item));
        return false;
    }
    if let Some(b) = bounds {
        if !b.contains_disc(p, 0.0) {
            c.error(
                Diagnostic::error(
                    path.clone(),
                    format!("point {p} is outside the map bounds {} to {}", b.min, b.max),
                )
                .item(item)
                .help("move the point inside map.bounds or enlarge the bounds"),
            );
            return false;
        }
    }
    true
}

/// The map, when it has no errors, and the part of an inline map that is
/// sound enough to check points against (valid bounds, valid obstacles and
/// regions) even when other parts have errors.
fn map(c: &mut Checker, spec: &MapSpec, base: Option<&Path>) -> MapOutcome {
    let path = root().key("map");
    let o: &MapObject = match spec {
        MapSpec::Open => return (Some(Map::Open), None, Vec::new()),
        MapSpec::Object(o) => o,
    };
    if let Some(file) = &o.file {
        let mut ok = true;
        if o.bounds.is_some() || !o.obstacles.is_empty() || !o.regions.is_empty() {
            c.error(
                Diagnostic::error(
                    path.key("file"),
                    "a map file cannot be combined with bounds, obstacles or regions",
                )
                .help("either reference a map file or describe the map inline"),
            );
            ok = false;
        }
        let format = match o.format.as_deref() {
            Some("robocup-gml") => Some(MapFileFormat::RobocupGml),
            Some(other) => {
                c.error(
                    Diagnostic::error(
                        path.key("format"),
                        format!("unknown map format \"{other}\""),
                    )
                    .help(format!(
                        "known map formats: {}",
                        MapFileFormat::NAMES.join(", ")
                    )),
                );
                None
            }
            None => {
                c.error(
                    Diagnostic::error(path.clone(), "map file without \"format\"")
                        .help("add \"format\": \"robocup-gml\""),
                );
                None
            }
        };
        let scale = o.scale.unwrap_or(1.0);
        if !(scale.is_finite() && scale > 0.0) {
            c.error(
                Diagnostic::error(
                    path.key("scale"),
                    format!("scale is {scale}; it must be greater than 0"),
                )
                .help("scale multiplies the map file's coordinates, e.g. 0.001 for millimetres"),
            );
            ok = false;
        }
        let resolved = base.map_or_else(|| Path::new(file).to_path_buf(), |b| b.join(file));
        if !resolved.is_file() {
            c.error(
                Diagnostic::error(
                    path.key("file"),
                    format!("map file {} does not exist", resolved.display()),
                )
                .help("paths are relative to the problem file's folder"),
            );
            ok = false;
        }
        let Some(format) = format.filter(|_| ok) else {
            return (None, None, Vec::new());
        };
        let loaded = match format {
            MapFileFormat::RobocupGml => super::robocup::load(&resolved, scale),
        };
        let m = match loaded {
            Ok(m) => m,
            Err(e) => {
                c.error(
                    Diagnostic::error(path.key("file"), format!("cannot load the map: {e}"))
                        .help("fix the map file or refer to another one"),
                );
                return (None, None, Vec::new());
            }
        };
        let ground = c.space("ground");
        let geometry = PolygonMap {
            bounds: m.bounds,
            obstacles: m
                .buildings
                .into_iter()
                .map(|b| Obstacle {
                    name: Some(format!("building-{}", b.id)),
                    polygon: b.polygon,
                    blocks: vec![ground],
                })
                .collect(),
            regions: m
                .roads
                .into_iter()
                .map(|r| Region {
                    name: Some(format!("road-{}", r.id)),
                    polygon: r.polygon,
                    spaces: vec![ground],
                })
                .collect(),
        };
        let map = Map::File {
            file: file.clone(),
            path: resolved,
            format,
            scale: o.scale,
            geometry: geometry.clone(),
        };
        return (Some(map), Some(geometry), m.places);
    }
    if o.format.is_some() {
        c.error(
            Diagnostic::error(path.key("format"), "\"format\" given without \"file\"")
                .help("add the map \"file\", or remove \"format\""),
        );
    }
    let Some(b) = &o.bounds else {
        c.error(
            Diagnostic::error(path, "map has no \"bounds\"").help(
                "add \"bounds\": {\"min\": [x, y], \"max\": [x, y]}, or use \"map\": \"open\"",
            ),
        );
        return (None, None, Vec::new());
    };
    let bounds_ok =
        b.min.is_finite() && b.max.is_finite() && b.min.x < b.max.x && b.min.y < b.max.y;
    if !bounds_ok {
        c.error(
            Diagnostic::error(
                path.key("bounds"),
                format!("bounds {} to {} are empty or not finite", b.min, b.max),
            )
            .help("min must be smaller than max in both x and y"),
        );
    }
    let obstacles: Vec<(Obstacle, bool)> = o
        .obstacles
        .iter()
        .enumerate()
        .map(|(i, ob)| {
            let (polygon, blocks, sound) =
                area(c, &path, "obstacles", i, &ob.name, &ob.polygon, &ob.blocks);
            let name = ob.name.clone();
            (
                Obstacle {
                    name,
                    polygon,
                    blocks,
                },
                sound,
            )
        })
        .collect();
    let regions: Vec<(Region, bool)> = o
        .regions
        .iter()
        .enumerate()
        .map(|(i, rg)| {
            let (polygon, spaces, sound) =
                area(c, &path, "regions", i, &rg.name, &rg.polygon, &rg.spaces);
            let name = rg.name.clone();
            (
                Region {
                    name,
                    polygon,
                    spaces,
                },
                sound,
            )
        })
        .collect();
    for (key, kind, names) in [
        (
            "obstacles",
            "obstacle",
            o.obstacles
                .iter()
                .map(|x| x.name.as_deref())
                .collect::<Vec<_>>(),
        ),
        (
            "regions",
            "region",
            o.regions.iter().map(|x| x.name.as_deref()).collect(),
        ),
    ] {
        let named = names
            .iter()
            .enumerate()
            .filter_map(|(i, n)| Some((path.key(key).index(i).key("name"), (*n)?)));
        Names::build(kind, named, &mut c.diags);
    }
    let ok = bounds_ok && obstacles.iter().all(|(_, s)| *s) && regions.iter().all(|(_, s)| *s);
    let all_regions_sound = regions.iter().all(|(_, s)| *s);
    let sound_obstacles: Vec<Obstacle> = obstacles
        .iter()
        .filter(|(_, s)| *s)
        .map(|(o, _)| o.clone())
        .collect();
    let obstacles: Vec<Obstacle> = obstacles.into_iter().map(|(o, _)| o).collect();
    let regions: Vec<Region> = regions.into_iter().map(|(r, _)| r).collect();
    let full = PolygonMap {
        bounds: Rect {
            min: b.min,
            max: b.max,
        },
        obstacles,
        regions,
    };
    if ok {
        return (Some(Map::Polygons(full.clone())), Some(full), Vec::new());
    }
    let checkable = bounds_ok.then(|| PolygonMap {
        bounds: full.bounds,
        obstacles: sound_obstacles,
        // Without a broken region, sound points could look outside every
        // region; check regions only when all are sound.
        regions: if all_regions_sound {
            full.regions.clone()
        } else {
            Vec::new()
        },
    });
    (None, checkable, Vec::new())
}

/// The map when it has no errors; the part of it sound enough to check
/// points against; places that a map file defines.
type MapOutcome = (Option<Map>, Option<PolygonMap>, Vec<(String, Point)>);

/// Checks one obstacle or region (`key` is `"obstacles"` or `"regions"`):
/// its polygon, its list of spaces and, with the others, its name. Returns
/// the polygon, the spaces and whether both are sound.
fn area(
    c: &mut Checker,
    map: &JsonPath,
    key: &'static str,
    i: usize,
    name: &Option<String>,
    polygon: &[Point],
    spaces: &[String],
) -> (Vec<Point>, Vec<SpaceId>, bool) {
    let (kind, spaces_key) = match key {
        "obstacles" => ("obstacle", "blocks"),
        _ => ("region", "spaces"),
    };
    let path = map.key(key).index(i);
    let item = name
        .as_ref()
        .map_or_else(|| format!("{kind} {i}"), |n| item_name(kind, n));
    let polygon_ok = c.polygon(polygon, path.clone(), &item);
    let spaces = spaces_list(c, spaces, path.key(spaces_key), &item, spaces_key);
    let sound = polygon_ok && spaces.is_some();
    (polygon.to_vec(), spaces.unwrap_or_default(), sound)
}

/// The spaces an obstacle blocks or a region belongs to; a space no species
/// moves in is allowed but warned about.
fn spaces_list(
    c: &mut Checker,
    names: &[String],
    path: JsonPath,
    item: &str,
    key: &str,
) -> Option<Vec<SpaceId>> {
    if names.is_empty() {
        c.error(
            Diagnostic::error(path, format!("\"{key}\" is empty"))
                .item(item)
                .help("name at least one space, e.g. [\"ground\"]"),
        );
        return None;
    }
    let species_spaces: Vec<&str> = c.file.species.iter().map(|s| s.space.as_str()).collect();
    let mut out = Vec::new();
    for (k, name) in names.iter().enumerate() {
        if !species_spaces.contains(&name.as_str()) {
            let mut d = Diagnostic::warning(
                path.index(k),
                format!("no species moves in space \"{name}\""),
            )
            .item(item);
            if let Some(s) = closest(name, species_spaces.iter().copied()) {
                d = d.help(format!("did you mean \"{s}\"?"));
            }
            c.diags.push(d);
        }
        let id = c.space(name);
        if !out.contains(&id) {
            out.push(id);
        }
    }
    Some(out)
}

type Pair = (Option<usize>, Option<usize>);

/// Resolves the task names of `precedence` or `mutex` pairs.
fn task_pairs(c: &mut Checker, tasks: &Names, key: &'static str) -> Vec<Pair> {
    let list = if key == "precedence" {
        &c.file.precedence
    } else {
        &c.file.mutex
    };
    let mut out: Vec<Pair> = Vec::new();
    for (k, (a, b)) in list.iter().enumerate() {
        let path = root().key(key).index(k);
        let item = format!("{key} [\"{a}\", \"{b}\"]");
        let ia = tasks.resolve(a, &path.index(0), &item, &mut c.diags);
        let ib = tasks.resolve(b, &path.index(1), &item, &mut c.diags);
        if a == b && ia.is_some() {
            let message = if key == "precedence" {
                format!("task \"{a}\" cannot precede itself")
            } else {
                format!("task \"{a}\" cannot be mutually exclusive with itself")
            };
            c.error(
                Diagnostic::error(path, message)
                    .item(item)
                    .help("remove this pair"),
            );
            out.push((None, None));
            continue;
        }
        let duplicate = ia.is_some()
            && ib.is_some()
            && out
                .iter()
                .any(|&(x, y)| (x, y) == (ia, ib) || (key == "mutex" && (y, x) == (ia, ib)));
        if duplicate {
            c.diags.push(
                Diagnostic::warning(
                    path,
                    format!("{key} pair [\"{a}\", \"{b}\"] is given more than once"),
                )
                .help("remove the repeated pair"),
            );
        }
        out.push((ia, ib));
    }
    out
}

fn precedence_network(c: &mut Checker, pairs: &[Pair], n: usize) -> Option<TaskNetwork> {
    let edges: Vec<(usize, usize)> = pairs
        .iter()
        .filter_map(|&(a, b)| Some((a?, b?)))
        .filter(|(a, b)| a != b)
        .collect();
    let complete = edges.len() == pairs.len();
    match TaskNetwork::new(n, &edges) {
        Ok(net) => complete.then_some(net),
        Err(cycles) => {
            for cycle in cycles {
                let names: Vec<&str> = cycle
                    .iter()
                    .map(|&t| c.file.tasks[t].name.as_str())
                    .collect();
                // Point at the pair that closes the cycle.
                let (last, first) = (cycle[cycle.len() - 1], cycle[0]);
                let k = pairs
                    .iter()
                    .position(|&p| p == (Some(last), Some(first)))
                    .unwrap_or(0);
                c.error(
                    Diagnostic::error(
                        root().key("precedence").index(k),
                        format!("precedence cycle: {} -> {}", names.join(" -> "), names[0]),
                    )
                    .help("precedence must be acyclic; remove or reverse one pair of this cycle"),
                );
            }
            None
        }
    }
}

fn solver(c: &mut Checker, s: &SolverSpec) {
    let path = root().key("solver");
    if let Some(a) = s.alpha {
        if !(0.0..=1.0).contains(&a) {
            c.error(
                Diagnostic::error(
                    path.key("alpha"),
                    format!("alpha is {a}; it must lie in [0, 1]"),
                )
                .help("alpha = 0 searches on APR alone, alpha = 1 on NSQ alone"),
            );
        }
    }
    for (key, value, known) in [
        ("algorithm", &s.algorithm, ALGORITHMS),
        ("planner", &s.planner, PLANNERS),
    ] {
        if let Some(v) = value {
            if !known.contains(&v.as_str()) {
                c.error(
                    Diagnostic::error(path.key(key), format!("unknown {key} \"{v}\""))
                        .help(format!("known: {}", known.join(", "))),
                );
            }
        }
    }
    if let Some(t) = s.time_limit {
        c.number(t, path.key("time_limit"), "solver", "time_limit", true);
    }
    for (key, v) in [("node_limit", s.node_limit), ("open_limit", s.open_limit)] {
        if v == Some(0) {
            c.error(Diagnostic::error(
                path.key(key),
                format!("{key} is 0; it must be at least 1"),
            ));
        }
    }
}

fn blocked_reason(map: &PolygonMap, b: Blocked, radius: f64, space: &str) -> String {
    match b {
        Blocked::OutsideBounds if radius > 0.0 => {
            format!("a disc of radius {radius} there leaves the map bounds")
        }
        Blocked::OutsideBounds => "it is outside the map bounds".to_string(),
        Blocked::Obstacle(i) => {
            let o = &map.obstacles[i];
            let name = o
                .name
                .as_ref()
                .map_or_else(|| format!("obstacle {i}"), |n| format!("obstacle \"{n}\""));
            if radius > 0.0 {
                format!("it is inside or within radius {radius} of {name}, which blocks {space}")
            } else {
                format!("it is inside {name}, which blocks {space}")
            }
        }
        Blocked::OutsideRegions => format!("it is outside every region of space {space}"),
    }
}

/// Checks that need robots, tasks and the map together: starting positions,
/// task points, trait capacity, and what is unused.
fn team_checks(
    c: &mut Checker,
    species: &[Option<Species>],
    robots: &[Option<Robot>],
    tasks: &[Option<Task>],
    map: Option<&PolygonMap>,
) {
    let file = c.file;
    let space_name = |c: &Checker, s: &Species| c.spaces[s.space.index()].clone();
    let stand = |c: &Checker, s: &Species, p: PointId| -> Result<(), Blocked> {
        map.map_or(Ok(()), |m| m.stand(s.space, c.points[p.index()], s.radius))
    };
    // Robots whose species and start resolved.
    let team: Vec<(usize, &Robot, &Species)> = robots
        .iter()
        .enumerate()
        .filter_map(|(i, r)| {
            let r = r.as_ref()?;
            Some((i, r, species[r.species.index()].as_ref()?))
        })
        .collect();
    let complete_team = team.len() == robots.len();

    for &(i, r, s) in &team {
        if let (Err(b), Some(m)) = (stand(c, s, r.at.point), map) {
            let reason = blocked_reason(m, b, s.radius, &space_name(c, s));
            c.error(
                Diagnostic::error(
                    root().key("robots").index(i).key("at"),
                    format!(
                        "robot cannot start at {}: {reason}",
                        c.points[r.at.point.index()]
                    ),
                )
                .item(item_name("robot", &r.name))
                .help(format!(
                    "move the robot to free space for species \"{}\"",
                    s.name
                )),
            );
        }
    }

    let n_traits = file.traits.len();
    for (ti, t) in tasks.iter().enumerate() {
        let Some(t) = t else { continue };
        if t.is_milestone() {
            continue;
        }
        let path = root().key("tasks").index(ti);
        let item = item_name("task", &t.name);
        let contributes =
            |s: &Species| (0..n_traits).any(|u| t.requires[u] > 0.0 && s.traits[u] > 0.0);
        // Task points: some contributing species must be able to stand there.
        let mut points_ok = true;
        let ends: &[(&str, Site)] = if t.to.point == t.from.point {
            &[("from", t.from)]
        } else {
            &[("from", t.from), ("to", t.to)]
        };
        for &(key, site) in ends {
            let helpers: Vec<&Species> = species
                .iter()
                .flatten()
                .filter(|s| contributes(s))
                .collect();
            if helpers.is_empty() {
                continue; // reported by the capacity check below
            }
            if helpers.iter().any(|s| stand(c, s, site.point).is_ok()) {
                continue;
            }
            points_ok = false;
            let m = map.expect("points are only blocked on polygon maps");
            let why: Vec<String> = helpers
                .iter()
                .map(|s| {
                    let b = stand(c, s, site.point).unwrap_err();
                    format!(
                        "{}: {}",
                        s.name,
                        blocked_reason(m, b, s.radius, &space_name(c, s))
                    )
                })
                .collect();
            c.error(
                Diagnostic::error(
                    path.key(key),
                    format!(
                        "no species that can contribute to this task can stand at {} ({})",
                        c.points[site.point.index()],
                        why.join("; ")
                    ),
                )
                .item(&item)
                .help("move the task point to free space, or change the obstacles"),
            );
        }
        // Capacity: the whole team, then those that can stand at both ends.
        for u in 0..n_traits {
            let need = t.requires[u];
            if need <= 0.0 {
                continue;
            }
            let trait_name = &file.traits[u];
            let at = path.key("requires").member(
                file.tasks[ti]
                    .requires
                    .0
                    .iter()
                    .position(|(k, _)| k == trait_name)
                    .unwrap_or(0),
                trait_name,
            );
            let total = team
                .iter()
                .map(|(_, _, s)| s.traits[u])
                .fold(0.0, |a, b| a + b);
            // Robots that did not resolve count as the best species, so that
            // the error is certain whatever they turn out to be.
            let best = species
                .iter()
                .flatten()
                .map(|s| s.traits[u])
                .fold(0.0, f64::max);
            let bound = total + (robots.len() - team.len()) as f64 * best;
            if bound < need * (1.0 - TRAIT_TOLERANCE) {
                let has = if complete_team {
                    format!("has only {total}")
                } else {
                    format!("has at most {bound}")
                };
                c.error(
                    Diagnostic::error(
                        at,
                        format!("requires {trait_name} {need}, but the whole team {has}"),
                    )
                    .item(&item)
                    .help(format!(
                        "lower the requirement or add robots with {trait_name}"
                    )),
                );
                continue;
            }
            if !points_ok || !complete_team {
                continue;
            }
            let reachable: f64 = team
                .iter()
                .filter(|(_, _, s)| {
                    stand(c, s, t.from.point).is_ok() && stand(c, s, t.to.point).is_ok()
                })
                .map(|(_, _, s)| s.traits[u])
                .sum();
            if reachable < need * (1.0 - TRAIT_TOLERANCE) {
                c.error(
                    Diagnostic::error(
                        at,
                        format!(
                            "requires {trait_name} {need}, but the robots that can stand at the task's from and to have only {reachable} (the team has {total})"
                        ),
                    )
                    .item(&item)
                    .help("move the task points to where robots with this trait can stand, or lower the requirement"),
                );
            }
        }
    }

    // Warnings about what nothing uses.
    let required: Vec<bool> = (0..n_traits)
        .map(|u| tasks.iter().flatten().any(|t| t.requires[u] > 0.0))
        .collect();
    if tasks.iter().all(Option::is_some) {
        for (u, name) in file.traits.iter().enumerate() {
            if !required[u] && c.traits.get(name) == Some(u) {
                c.diags.push(
                    Diagnostic::warning(
                        root().key("traits").index(u),
                        format!("no task requires trait \"{name}\""),
                    )
                    .item(item_name("trait", name))
                    .help("remove it, or ignore this if it is kept for other problems"),
                );
            }
        }
        for &(i, r, s) in &team {
            if !(0..n_traits).any(|u| required[u] && s.traits[u] > 0.0) {
                c.diags.push(
                    Diagnostic::warning(
                        root().key("robots").index(i),
                        "robot can contribute to no task: its species has none of the traits the tasks require",
                    )
                    .item(item_name("robot", &r.name))
                    .help("it will never be allocated; remove it or give its species useful traits"),
                );
            }
        }
    }
}

/// The document that reads back as `p`.
pub(super) fn to_file(p: &Problem) -> ProblemFile {
    use super::file::{BoundsSpec, ObstacleSpec, RobotSpec, TaskSpec};
    let traits = |row: &[f64]| {
        Entries(
            row.iter()
                .enumerate()
                .filter(|(_, &v)| v != 0.0)
                .map(|(u, &v)| (p.traits[u].clone(), v))
                .collect(),
        )
    };
    let site = |s: Site| match s.place {
        Some(pl) => PointSpec::Place(p.places[pl.index()].name.clone()),
        None => PointSpec::At(p.point(s.point)),
    };
    let space = |id: SpaceId| p.spaces[id.index()].clone();
    let map = match &p.map {
        Map::Open => MapSpec::Open,
        Map::Polygons(m) => MapSpec::Object(MapObject {
            bounds: Some(BoundsSpec {
                min: m.bounds.min,
                max: m.bounds.max,
            }),
            obstacles: m
                .obstacles
                .iter()
                .map(|o| ObstacleSpec {
                    name: o.name.clone(),
                    polygon: o.polygon.clone(),
                    blocks: o.blocks.iter().map(|&s| space(s)).collect(),
                })
                .collect(),
            regions: m
                .regions
                .iter()
                .map(|r| RegionSpec {
                    name: r.name.clone(),
                    polygon: r.polygon.clone(),
                    spaces: r.spaces.iter().map(|&s| space(s)).collect(),
                })
                .collect(),
            file: None,
            format: None,
            scale: None,
        }),
        Map::File {
            file,
            format,
            scale,
            ..
        } => MapSpec::Object(MapObject {
            file: Some(file.clone()),
            format: Some(format.name().to_string()),
            scale: *scale,
            ..MapObject::default()
        }),
    };
    let task_pair = |&(a, b): &(TaskId, TaskId)| {
        (
            p.tasks[a.index()].name.clone(),
            p.tasks[b.index()].name.clone(),
        )
    };
    ProblemFile {
        format: PROBLEM_FORMAT.to_string(),
        name: p.name.clone(),
        description: p.description.clone(),
        traits: p.traits.clone(),
        map,
        places: Entries(
            p.places
                .iter()
                .filter(|pl| !pl.from_map)
                .map(|pl| (pl.name.clone(), p.point(pl.point)))
                .collect(),
        ),
        species: p
            .species
            .iter()
            .map(|s| SpeciesSpec {
                name: s.name.clone(),
                traits: traits(&s.traits),
                speed: s.speed,
                radius: s.radius,
                space: space(s.space),
            })
            .collect(),
        robots: p
            .robots
            .iter()
            .map(|r| RobotSpec {
                name: r.name.clone(),
                species: p.species[r.species.index()].name.clone(),
                at: site(r.at),
            })
            .collect(),
        tasks: p
            .tasks
            .iter()
            .map(|t| TaskSpec {
                name: t.name.clone(),
                requires: traits(&t.requires),
                duration: t.duration,
                from: site(t.from),
                to: t.to_given.then(|| site(t.to)),
            })
            .collect(),
        precedence: p.precedence.iter().map(task_pair).collect(),
        mutex: p.mutex.iter().map(task_pair).collect(),
        solver: (p.solver != SolverSpec::default()).then(|| p.solver.clone()),
    }
}
