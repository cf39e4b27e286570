//! grstapse's ITAGS problem inputs (the JSON its `ItagsProblemInputs`
//! reads), read into `itags-problem/1`:
//!
//! - `motion_planners[]`: each an `environment_parameters` object
//!   (`configuration_type` `"ompl"`, `environment_type` `"pgm"`,
//!   `yaml_filepath`: a map's YAML file) with `mp_type` and `mp_parameters`
//!   (grstapse's sampling planners and their timeouts: not carried over,
//!   itags plans with its own planners);
//! - `species[]`: `name`, `traits` (one number per trait), `bounding_radius`,
//!   `speed`, `mp_index` (which motion planner, and so which map);
//! - `robots[]`: `name`, `species` (a species' name),
//!   `initial_configuration`;
//! - `tasks[]`: optional `name`, `duration` (the static duration),
//!   `desired_traits`, `initial_configuration`, `terminal_configuration`;
//! - `plan_task_indices`: the tasks to allocate, by index (default all);
//! - `precedence_constraints`: pairs `[a, b]` of indices into the plan
//!   tasks: a ends before b starts.
//!
//! A configuration is `{"configuration_type": "ompl", "state_space_type":
//! "se2", "goal_type": "state", "x", "y", "yaw"}`; its x and y become the
//! point (itags robots have no heading). Every species moves in the
//! `ground` space of one map, the ROS map read with `"convention":
//! "grstapse"`, so that the problem's coordinates are the source's and a
//! cell is blocked exactly where grstapse sees an obstacle (see
//! docs/maps.md). What cannot be expressed is an [`ImportError`] naming the
//! entry: graph or 3-D configurations, Dubins environments, species on
//! different maps, mutex constraints, trait reductions other than
//! summation, GRSTAPS task-planning inputs (`pddl`), unknown keys. Solver
//! parameters (`alpha`, `itags_parameters`, `scheduler_parameters`, ...) are
//! ignored with a warning.

use std::collections::HashSet;
use std::path::{Component, Path, PathBuf};

use serde_json::{Map, Value};

use super::read::{array, get, index, non_negative, number, object, string};
use super::{ImportError, Imported};
use crate::geometry::Point;
use crate::problem::file::{
    Entries, MapObject, MapSpec, PROBLEM_FORMAT, PointSpec, ProblemFile, RobotSpec, SpeciesSpec,
    TaskSpec,
};
use crate::world::ros::MapConvention;

/// The space every imported species moves in.
const SPACE: &str = "ground";

/// The keys read into the problem.
const IMPORTED: [&str; 7] = [
    "motion_planners",
    "species",
    "robots",
    "tasks",
    "plan_task_indices",
    "precedence_constraints",
    "robot_traits_matrix_reduction",
];

/// Solver parameters and bookkeeping, which do not change the problem:
/// ignored, with a warning.
const IGNORED: [&str; 7] = [
    "alpha",
    "itags_parameters",
    "scheduler_parameters",
    "worst_makespan",
    "fcpop_parameters",
    "task_with_prec",
    "action_finish",
];

/// Keys that state what itags cannot import, with why.
const REFUSED: [(&str, &str); 4] = [
    (
        "mutex_constraints",
        "mutex constraints are not imported (grstapse's ITAGS loader does not read them); remove the key to import the problem without them",
    ),
    (
        "precedence_set_mutex_constraints",
        "mutex constraints are not imported; remove the key to import the problem without them",
    ),
    (
        "pddl",
        "a GRSTAPS problem with task planning (PDDL) cannot be imported; itags imports ITAGS problems, whose tasks are given in \"tasks\"",
    ),
    (
        "task_associations",
        "a GRSTAPS problem with task planning cannot be imported; itags imports ITAGS problems, whose tasks are given in \"tasks\"",
    ),
];

/// What the import needs besides the text: trait names and where files are.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// `--traits`: one name per entry of the trait vectors; default
    /// `trait-0`, `trait-1`, ...
    pub traits: Option<Vec<String>>,
    /// The grstapse file's folder: a relative `yaml_filepath` is tried
    /// against it, then each of its parents (grstapse resolves it against
    /// its working directory, often the repository's root).
    pub folder: PathBuf,
    /// `--root`: resolve a relative `yaml_filepath` against this folder
    /// only.
    pub root: Option<PathBuf>,
    /// The folder the problem will be written to: `map.ros` is written
    /// relative to it; None writes the absolute path.
    pub out_dir: Option<PathBuf>,
}

/// Reads grstapse's JSON `text` into a problem named `name`.
pub fn import(text: &str, name: &str, options: &Options) -> Result<Imported, ImportError> {
    let doc: Value = serde_json::from_str(text)
        .map_err(|e| ImportError::new("(document)", format!("not JSON: {e}")))?;
    let top = object(&doc, "(document)")?;
    let mut warnings = check_keys(top)?;
    let maps = motion_planners(get(top, "motion_planners", "")?, options)?;
    let species = read_species(get(top, "species", "")?, maps.len())?;
    let width = species[0].traits.len();
    let traits = trait_names(options.traits.as_deref(), width)?;
    let map = shared_map(&species, &maps)?;
    let mut yaw = false;
    let robots = read_robots(get(top, "robots", "")?, &species, &mut yaw)?;
    let tasks = read_tasks(get(top, "tasks", "")?, width, &mut yaw)?;
    let plan = plan_tasks(top.get("plan_task_indices"), tasks.len())?;
    let precedence = precedence(top.get("precedence_constraints"), &plan, &tasks)?;
    let left_out: Vec<&str> = (0..tasks.len())
        .filter(|i| !plan.contains(i))
        .map(|i| tasks[i].name.as_str())
        .collect();
    if !left_out.is_empty() {
        warnings.push(format!(
            "tasks not in plan_task_indices are left out, as grstapse's ITAGS leaves them out: {}",
            left_out.join(", ")
        ));
    }
    if yaw {
        warnings.push(
            "configurations' yaw is ignored: itags robots have no heading (grstapse's SE2 \
             path lengths also count turning)"
                .into(),
        );
    }
    let described = format!(
        "Imported from grstapse ({} robots, {} tasks, {width} traits); map read as grstapse reads it",
        robots.len(),
        plan.len()
    );
    let file = ProblemFile {
        format: PROBLEM_FORMAT.into(),
        name: name.into(),
        description: Some(described),
        traits: traits.clone(),
        map: MapSpec::Object(MapObject {
            ros: Some(map_path(&maps[map], options)?),
            convention: Some(MapConvention::Grstapse.name().into()),
            ..MapObject::default()
        }),
        places: Entries::default(),
        species: species.iter().map(|s| s.to_spec(&traits)).collect(),
        robots,
        tasks: plan.iter().map(|&i| tasks[i].to_spec(&traits)).collect(),
        precedence,
        mutex: Vec::new(),
        solver: None,
    };
    Ok(Imported { file, warnings })
}

/// Checks the top-level keys: refused ones and unknown ones are errors,
/// ignored ones a warning.
fn check_keys(top: &Map<String, Value>) -> Result<Vec<String>, ImportError> {
    let mut ignored = Vec::new();
    for (key, value) in top {
        if let Some((_, why)) = REFUSED.iter().find(|(k, _)| k == key) {
            return Err(ImportError::new(key.as_str(), *why));
        }
        if key == "robot_traits_matrix_reduction" {
            summation_only(value)?;
        } else if IGNORED.contains(&key.as_str()) {
            ignored.push(key.as_str());
        } else if !IMPORTED.contains(&key.as_str()) {
            return Err(ImportError::new(
                key.as_str(),
                format!(
                    "unknown key; grstapse's ITAGS problems have {} (and the solver parameters {}); \
                     a key itags does not know may state a constraint, so remove it only if it does not",
                    IMPORTED.join(", "),
                    IGNORED.join(", ")
                ),
            ));
        }
    }
    if ignored.is_empty() {
        return Ok(Vec::new());
    }
    Ok(vec![format!(
        "ignored (solver parameters and bookkeeping; itags has its own solver options): {}",
        ignored.join(", ")
    )])
}

/// `robot_traits_matrix_reduction`: itags adds the members' traits, so
/// only `"summation"` reductions are imported.
fn summation_only(v: &Value) -> Result<(), ImportError> {
    let entry = "robot_traits_matrix_reduction.reduction_types";
    let rows = array(
        get(
            object(v, "robot_traits_matrix_reduction")?,
            "reduction_types",
            "robot_traits_matrix_reduction",
        )?,
        entry,
    )?;
    for (i, row) in rows.iter().enumerate() {
        for (j, kind) in array(row, &format!("{entry}[{i}]"))?.iter().enumerate() {
            let at = format!("{entry}[{i}][{j}]");
            if string(kind, &at)? != "summation" {
                return Err(ImportError::new(
                    at,
                    format!(
                        "is {kind}; itags adds the coalition members' traits, so only \"summation\" is imported"
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// A species as grstapse gives it.
struct Species {
    name: String,
    traits: Vec<f64>,
    radius: f64,
    speed: f64,
    mp_index: usize,
}

impl Species {
    fn to_spec(&self, names: &[String]) -> SpeciesSpec {
        SpeciesSpec {
            name: self.name.clone(),
            traits: nonzero(names, &self.traits),
            speed: self.speed,
            radius: self.radius,
            space: SPACE.into(),
        }
    }
}

/// A task as grstapse gives it.
struct Task {
    name: String,
    duration: f64,
    desired: Vec<f64>,
    from: Point,
    to: Point,
}

impl Task {
    fn to_spec(&self, names: &[String]) -> TaskSpec {
        TaskSpec {
            name: self.name.clone(),
            requires: nonzero(names, &self.desired),
            duration: self.duration,
            from: PointSpec::At(self.from),
            to: (self.to != self.from).then_some(PointSpec::At(self.to)),
        }
    }
}

/// The non-zero entries of a trait vector, by name (a trait left out
/// counts as 0).
fn nonzero(names: &[String], values: &[f64]) -> Entries<f64> {
    Entries(
        names
            .iter()
            .zip(values)
            .filter(|&(_, &v)| v != 0.0)
            .map(|(n, &v)| (n.clone(), v))
            .collect(),
    )
}

/// `motion_planners`: each planner's map, resolved.
fn motion_planners(v: &Value, options: &Options) -> Result<Vec<PathBuf>, ImportError> {
    let planners = array(v, "motion_planners")?;
    if planners.is_empty() {
        return Err(ImportError::new(
            "motion_planners",
            "empty; species need a motion planner",
        ));
    }
    planners
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let entry = format!("motion_planners[{i}].environment_parameters");
            let env = object(get(object(p, &format!("motion_planners[{i}]"))?, "environment_parameters", &format!("motion_planners[{i}]"))?, &entry)?;
            let kind = string(get(env, "configuration_type", &entry)?, &format!("{entry}.configuration_type"))?;
            if kind != "ompl" {
                return Err(ImportError::new(
                    format!("{entry}.configuration_type"),
                    format!("is \"{kind}\"; only \"ompl\" environments (PGM maps) are imported (grstapse's ITAGS does not load graph environments either)"),
                ));
            }
            let kind = string(get(env, "environment_type", &entry)?, &format!("{entry}.environment_type"))?;
            if kind != "pgm" {
                return Err(ImportError::new(
                    format!("{entry}.environment_type"),
                    format!("is \"{kind}\"; only \"pgm\" environments are imported"),
                ));
            }
            if env.get("dubins").and_then(Value::as_bool) == Some(true) {
                return Err(ImportError::new(
                    format!("{entry}.dubins"),
                    "is true; itags paths are not Dubins curves, so travel times would change",
                ));
            }
            let file = string(get(env, "yaml_filepath", &entry)?, &format!("{entry}.yaml_filepath"))?;
            resolve(file, &format!("{entry}.yaml_filepath"), options)
        })
        .collect()
}

/// A map's YAML file: an absolute path as it is; a relative one against
/// `--root`, or else the grstapse file's folder and each of its parents.
fn resolve(file: &str, entry: &str, options: &Options) -> Result<PathBuf, ImportError> {
    let given = Path::new(file);
    let tried: Vec<PathBuf> = if given.is_absolute() {
        vec![given.to_path_buf()]
    } else if let Some(root) = &options.root {
        vec![root.join(given)]
    } else {
        let folder =
            std::fs::canonicalize(&options.folder).unwrap_or_else(|_| options.folder.clone());
        folder.ancestors().map(|d| d.join(given)).collect()
    };
    match tried.iter().find(|p| p.is_file()) {
        Some(found) => Ok(std::fs::canonicalize(found).unwrap_or_else(|_| found.clone())),
        None => Err(ImportError::new(
            entry,
            format!(
                "map file \"{file}\" not found; tried {} (give --root DIR, the folder grstapse ran in)",
                tried
                    .iter()
                    .map(|p| p.display().to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )),
    }
}

/// `species`: at least one, all with trait vectors of one length.
fn read_species(v: &Value, planners: usize) -> Result<Vec<Species>, ImportError> {
    let items = array(v, "species")?;
    if items.is_empty() {
        return Err(ImportError::new(
            "species",
            "empty; a problem needs robots of some species",
        ));
    }
    let mut names = HashSet::new();
    let mut out: Vec<Species> = Vec::new();
    for (i, s) in items.iter().enumerate() {
        let entry = format!("species[{i}]");
        let o = object(s, &entry)?;
        let name = unique_name(
            get(o, "name", &entry)?,
            &format!("{entry}.name"),
            &mut names,
        )?;
        let traits = amounts(get(o, "traits", &entry)?, &format!("{entry}.traits"))?;
        if let Some(first) = out.first() {
            if traits.len() != first.traits.len() {
                return Err(ImportError::new(
                    format!("{entry}.traits"),
                    format!(
                        "has {} entries, species[0].traits has {}",
                        traits.len(),
                        first.traits.len()
                    ),
                ));
            }
        } else if traits.is_empty() {
            return Err(ImportError::new(
                format!("{entry}.traits"),
                "is empty; give one number per trait",
            ));
        }
        let radius = non_negative(
            get(o, "bounding_radius", &entry)?,
            &format!("{entry}.bounding_radius"),
        )?;
        let speed = number(get(o, "speed", &entry)?, &format!("{entry}.speed"))?;
        if speed <= 0.0 {
            return Err(ImportError::new(
                format!("{entry}.speed"),
                format!("is {speed}; must be more than 0"),
            ));
        }
        let mp_index = index(
            get(o, "mp_index", &entry)?,
            &format!("{entry}.mp_index"),
            planners,
            "motion_planners",
        )?;
        out.push(Species {
            name,
            traits,
            radius,
            speed,
            mp_index,
        });
    }
    Ok(out)
}

/// The motion planner whose map every species uses; an error when species
/// use different maps (an itags problem has one map).
fn shared_map(species: &[Species], maps: &[PathBuf]) -> Result<usize, ImportError> {
    let first = species[0].mp_index;
    for (i, s) in species.iter().enumerate() {
        if maps[s.mp_index] != maps[first] {
            return Err(ImportError::new(
                format!("species[{i}].mp_index"),
                format!(
                    "motion planner {} uses map {}, but species[0]'s ({first}) uses {}; an itags problem has one map, so species on different maps cannot be imported",
                    s.mp_index,
                    maps[s.mp_index].display(),
                    maps[first].display()
                ),
            ));
        }
    }
    Ok(first)
}

/// The trait names: `given` (one per entry) or `trait-0`, `trait-1`, ...
fn trait_names(given: Option<&[String]>, width: usize) -> Result<Vec<String>, ImportError> {
    let Some(names) = given else {
        return Ok((0..width).map(|k| format!("trait-{k}")).collect());
    };
    if names.len() != width {
        return Err(ImportError::new(
            "--traits",
            format!(
                "gives {} names, but the trait vectors (species[0].traits) have {width} entries",
                names.len()
            ),
        ));
    }
    let mut seen = HashSet::new();
    for n in names {
        if n.is_empty() || !seen.insert(n.as_str()) {
            return Err(ImportError::new(
                "--traits",
                format!("\"{n}\": names must be non-empty and different"),
            ));
        }
    }
    Ok(names.to_vec())
}

/// `robots`: each of a species named in `species`.
fn read_robots(
    v: &Value,
    species: &[Species],
    yaw: &mut bool,
) -> Result<Vec<RobotSpec>, ImportError> {
    let mut names = HashSet::new();
    array(v, "robots")?
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let entry = format!("robots[{i}]");
            let o = object(r, &entry)?;
            let name = unique_name(
                get(o, "name", &entry)?,
                &format!("{entry}.name"),
                &mut names,
            )?;
            let kind = string(get(o, "species", &entry)?, &format!("{entry}.species"))?;
            if !species.iter().any(|s| s.name == kind) {
                return Err(ImportError::new(
                    format!("{entry}.species"),
                    format!("\"{kind}\" is not the name of one of the species"),
                ));
            }
            let at = configuration(
                get(o, "initial_configuration", &entry)?,
                &format!("{entry}.initial_configuration"),
                yaw,
            )?;
            Ok(RobotSpec {
                name,
                species: kind.into(),
                at: PointSpec::At(at),
            })
        })
        .collect()
}

/// `tasks`, unnamed ones named `task-i`.
fn read_tasks(v: &Value, width: usize, yaw: &mut bool) -> Result<Vec<Task>, ImportError> {
    let mut names = HashSet::new();
    array(v, "tasks")?
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let entry = format!("tasks[{i}]");
            let o = object(t, &entry)?;
            let default = Value::String(format!("task-{i}"));
            let name = match o.get("name") {
                Some(Value::String(s)) if s.is_empty() => &default,
                Some(n) => n,
                None => &default,
            };
            let name = unique_name(name, &format!("{entry}.name"), &mut names)?;
            let duration = non_negative(get(o, "duration", &entry)?, &format!("{entry}.duration"))?;
            let desired = amounts(
                get(o, "desired_traits", &entry)?,
                &format!("{entry}.desired_traits"),
            )?;
            if desired.len() != width {
                return Err(ImportError::new(
                    format!("{entry}.desired_traits"),
                    format!(
                        "has {} entries; the species' trait vectors have {width}",
                        desired.len()
                    ),
                ));
            }
            let from = configuration(
                get(o, "initial_configuration", &entry)?,
                &format!("{entry}.initial_configuration"),
                yaw,
            )?;
            let to = configuration(
                get(o, "terminal_configuration", &entry)?,
                &format!("{entry}.terminal_configuration"),
                yaw,
            )?;
            Ok(Task {
                name,
                duration,
                desired,
                from,
                to,
            })
        })
        .collect()
}

/// A configuration: an OMPL SE2 state; its x and y, and whether its yaw is
/// not 0 (into `yaw`).
fn configuration(v: &Value, entry: &str, yaw: &mut bool) -> Result<Point, ImportError> {
    let o = object(v, entry)?;
    for (key, want, why) in [
        (
            "configuration_type",
            "ompl",
            "graph configurations are not imported (grstapse's ITAGS does not load them either)",
        ),
        ("state_space_type", "se2", "itags plans in the plane (x, y)"),
        (
            "goal_type",
            "state",
            "grstapse implements only single states",
        ),
    ] {
        let at = format!("{entry}.{key}");
        let got = string(get(o, key, entry)?, &at)?;
        if got != want {
            return Err(ImportError::new(
                at,
                format!("is \"{got}\"; only \"{want}\" is imported: {why}"),
            ));
        }
    }
    let x = number(get(o, "x", entry)?, &format!("{entry}.x"))?;
    let y = number(get(o, "y", entry)?, &format!("{entry}.y"))?;
    if let Some(w) = o.get("yaw") {
        *yaw |= number(w, &format!("{entry}.yaw"))? != 0.0;
    }
    Ok(Point::new(x, y))
}

/// `plan_task_indices`: distinct task indices; default every task.
fn plan_tasks(v: Option<&Value>, tasks: usize) -> Result<Vec<usize>, ImportError> {
    let Some(v) = v else {
        return Ok((0..tasks).collect());
    };
    let mut out = Vec::new();
    for (k, i) in array(v, "plan_task_indices")?.iter().enumerate() {
        let entry = format!("plan_task_indices[{k}]");
        let i = index(i, &entry, tasks, "tasks")?;
        if out.contains(&i) {
            return Err(ImportError::new(
                entry,
                format!("task {i} is listed twice; itags has each task once"),
            ));
        }
        out.push(i);
    }
    Ok(out)
}

/// `precedence_constraints`: pairs of plan task indices, as task names.
fn precedence(
    v: Option<&Value>,
    plan: &[usize],
    tasks: &[Task],
) -> Result<Vec<(String, String)>, ImportError> {
    let Some(v) = v else {
        return Ok(Vec::new());
    };
    array(v, "precedence_constraints")?
        .iter()
        .enumerate()
        .map(|(k, pair)| {
            let entry = format!("precedence_constraints[{k}]");
            let items = array(pair, &entry)?;
            if items.len() != 2 {
                return Err(ImportError::new(
                    entry,
                    format!(
                        "has {} entries; expected [a, b], two plan task indices",
                        items.len()
                    ),
                ));
            }
            let a = index(
                &items[0],
                &format!("{entry}[0]"),
                plan.len(),
                "plan_task_indices",
            )?;
            let b = index(
                &items[1],
                &format!("{entry}[1]"),
                plan.len(),
                "plan_task_indices",
            )?;
            if a == b {
                return Err(ImportError::new(entry, "a task cannot precede itself"));
            }
            Ok((tasks[plan[a]].name.clone(), tasks[plan[b]].name.clone()))
        })
        .collect()
}

/// `map.ros`: the YAML file relative to the output's folder, or absolute.
fn map_path(yaml: &Path, options: &Options) -> Result<String, ImportError> {
    let path = match &options.out_dir {
        Some(dir) => {
            let dir = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.clone());
            relative(&dir, yaml)
        }
        None => yaml.to_path_buf(),
    };
    path.to_str().map(str::to_string).ok_or_else(|| {
        ImportError::new(
            "motion_planners",
            format!("the map's path {} is not UTF-8", path.display()),
        )
    })
}

/// `to` relative to the folder `from` (both absolute), or `to` itself when
/// they share nothing but the root.
fn relative(from: &Path, to: &Path) -> PathBuf {
    let f: Vec<Component> = from.components().collect();
    let t: Vec<Component> = to.components().collect();
    let common = f.iter().zip(&t).take_while(|(a, b)| a == b).count();
    if common <= 1 {
        return to.to_path_buf();
    }
    let mut out: PathBuf = f[common..].iter().map(|_| Component::ParentDir).collect();
    out.extend(&t[common..]);
    out
}

/// An array of numbers >= 0 (a trait vector).
fn amounts(v: &Value, entry: &str) -> Result<Vec<f64>, ImportError> {
    array(v, entry)?
        .iter()
        .enumerate()
        .map(|(k, x)| non_negative(x, &format!("{entry}[{k}]")))
        .collect()
}

/// A non-empty name not yet in `seen`.
fn unique_name(v: &Value, entry: &str, seen: &mut HashSet<String>) -> Result<String, ImportError> {
    let name = string(v, entry)?;
    if name.is_empty() {
        return Err(ImportError::new(entry, "is empty; names must be non-empty"));
    }
    if !seen.insert(name.to_string()) {
        return Err(ImportError::new(
            entry,
            format!("\"{name}\" is taken by an earlier entry; names must differ"),
        ));
    }
    Ok(name.to_string())
}
