//! The extension module `itags._native` behind the Python package `itags`
//! (python/itags). Plain Python data in and out: every document is a dict
//! shaped as its JSON format says, and every function does what the `itags`
//! command of the same name does, with the same words for the same faults.
//! The work runs with the GIL released; Ctrl-C stops a solve.

use std::path::PathBuf;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use itags::Cancel;
use itags::domain::{Domain, DomainOptions, Generator, MapKind};
use itags::geometry::Point;
use itags::problem::{AllocationError, PlannerKind, read_allocation, to_pretty_json};
use itags::solution::SolutionFile;
use itags::solve::{Algorithm, Choices, Evaluate, Solver};

mod input;
mod run;

use input::{Source, from_json, named, source, whole};

pyo3::create_exception!(
    itags,
    ValidationError,
    pyo3::exceptions::PyValueError,
    "A problem that validation rejects. `str(e)` is what `itags validate` prints; `e.diagnostics` is the list `itags.validate` returns."
);

pyo3::create_exception!(
    itags,
    ProblemWarning,
    pyo3::exceptions::PyUserWarning,
    "Something suspicious in a problem that still loads (an unknown key, a trait no task requires), in the words `itags validate` prints. Silence it with `warnings.simplefilter(\"ignore\", itags.ProblemWarning)`."
);

/// Solves a problem and returns the `itags-solution/1` document, exactly
/// as `itags solve` writes it (its `status` says solved, infeasible, limit
/// or incomplete).
///
/// `problem` is a dict, JSON text, or the path of a problem file (a map
/// file it names resolves against the file's folder; for a dict or text,
/// against the working directory). Every option left as None keeps the
/// problem's own `solver` choice, else the default, as the command line
/// does: `algorithm` ("itags", "sequential", "exact", "cfla", "cfla2",
/// "ccf"), `alpha` (the weight of NSQ in TETAQ = (1 - alpha) APR + alpha
/// NSQ), `planner` ("visibility", "lazy-prm", "straight"), `time_limit` and
/// `improve` (seconds), `node_limit`, `memory_limit` (bytes, or text such as
/// "4GiB"; default 2GiB), `evaluate` ("all" or a number of children),
/// `step` (seconds per step of the baselines), `seed`, `dive` (False: never
/// the greedy dive that gives ITAGS an answer when its search goes long
/// without one).
///
/// `progress`, a callable, is called about four times a second while the
/// search runs (ITAGS, ITAGS_S and exact; the baselines report nothing)
/// with a dict: `seconds`, `expanded`, `generated`, `open`, `best_apr`, and
/// `incumbent` (the best makespan so far while improving, else None). An
/// exception it raises stops the solve and is raised by `solve`.
///
/// Raises ValidationError for a problem validation rejects, OSError for a
/// file that cannot be read, ValueError for an option out of range, and
/// KeyboardInterrupt when Ctrl-C stops the solve.
#[pyfunction]
#[pyo3(signature = (problem, *, algorithm=None, alpha=None, planner=None, time_limit=None,
    node_limit=None, memory_limit=None, evaluate=None, improve=None, step=None, seed=None,
    dive=None, progress=None))]
#[allow(clippy::too_many_arguments)]
fn solve<'py>(
    py: Python<'py>,
    problem: &Bound<'py, PyAny>,
    algorithm: Option<&str>,
    alpha: Option<f64>,
    planner: Option<&str>,
    time_limit: Option<f64>,
    node_limit: Option<&Bound<'py, PyAny>>,
    memory_limit: Option<&Bound<'py, PyAny>>,
    evaluate: Option<&Bound<'py, PyAny>>,
    improve: Option<f64>,
    step: Option<f64>,
    seed: Option<&Bound<'py, PyAny>>,
    dive: Option<bool>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let choices = Choices {
        algorithm: named::<Algorithm>(algorithm, "algorithm")?,
        alpha,
        planner: named::<PlannerKind>(planner, "planner")?,
        time_limit,
        node_limit: whole(node_limit, "node_limit", 1)?,
        memory_limit: bytes(memory_limit)?,
        evaluate: evaluate.map(evaluate_choice).transpose()?,
        improve,
        step,
        seed: whole(seed, "seed", 0)?,
        dive,
    };
    let problem = input::problem_warned(py, &source(problem, "problem")?)?;
    let mut options = choices
        .options(&problem)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let cancel = Cancel::new();
    options.cancel = Some(cancel.clone());
    let callback = progress.map(Bound::unbind);
    let (text, failed) = run::detached(
        py,
        || cancel.cancel(),
        || {
            // What the callback raised; once it has, it is not called again.
            let mut failed: Option<PyErr> = None;
            let outcome = Solver::new(&problem, options).solve_with(|p| {
                let Some(callback) = callback.as_ref().filter(|_| failed.is_none()) else {
                    return;
                };
                if let Err(e) = Python::attach(|py| callback.call1(py, (progress_dict(py, p)?,))) {
                    cancel.cancel();
                    failed = Some(e);
                }
            });
            (to_pretty_json(&outcome.solution), failed)
        },
    )?;
    if let Some(e) = failed {
        return Err(e);
    }
    from_json(py, &text)
}

/// A search's progress report as a dict.
fn progress_dict<'py>(py: Python<'py>, p: &itags::solve::Progress) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("seconds", p.seconds)?;
    d.set_item("expanded", p.expanded)?;
    d.set_item("generated", p.generated)?;
    d.set_item("open", p.open)?;
    d.set_item("best_apr", p.best_apr)?;
    d.set_item("incumbent", p.incumbent)?;
    Ok(d)
}

/// `memory_limit`: a number of bytes, or text such as "4GiB" or "500MB".
fn bytes(value: Option<&Bound<'_, PyAny>>) -> PyResult<Option<u64>> {
    let Some(value) = value else {
        return Ok(None);
    };
    itags::solve::parse_bytes(&text_of(value)?)
        .map(Some)
        .map_err(|e| PyValueError::new_err(format!("memory_limit: {e}")))
}

/// A `str` as it is, anything else (a number) as `str()` writes it.
fn text_of(value: &Bound<'_, PyAny>) -> PyResult<String> {
    match value.extract::<String>() {
        Ok(t) => Ok(t),
        Err(_) => Ok(value.str()?.to_string()),
    }
}

/// `evaluate`: "all" or a number of children.
fn evaluate_choice(value: &Bound<'_, PyAny>) -> PyResult<Evaluate> {
    text_of(value)?
        .parse()
        .map_err(|e| PyValueError::new_err(format!("evaluate: {e}")))
}

/// Validates a problem: the list of what validation found (errors stop it
/// from loading, warnings do not), each a dict with `severity`, `message`,
/// `path`, `item`, `hint`, `line`, `column` and `text` (the line as
/// `itags validate` prints it). Empty: nothing to say. Raises OSError for a
/// file that cannot be read.
#[pyfunction]
fn validate<'py>(py: Python<'py>, problem: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyList>> {
    match input::problem(py, &source(problem, "problem")?) {
        Ok((_, warnings)) => input::diagnostics(py, &warnings),
        Err(e) if e.is_instance_of::<ValidationError>(py) => {
            Ok(e.value(py).getattr("diagnostics")?.cast_into::<PyList>()?)
        }
        Err(e) => Err(e),
    }
}

/// Checks a solution against its problem with the independent verifier:
/// the list of violations, each a dict with `rule`, `message` and `text`
/// (the line as `itags verify` prints it). Empty: the solution is valid.
/// `solution` is a dict, JSON text or a path, as `problem` is.
#[pyfunction]
fn verify<'py>(
    py: Python<'py>,
    problem: &Bound<'py, PyAny>,
    solution: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyList>> {
    let problem = input::problem_warned(py, &source(problem, "problem")?)?;
    let solution = solution_file(&source(solution, "solution")?)?;
    let violations = run::detached(py, || {}, || itags::verify(&problem, &solution))?;
    let out = PyList::empty(py);
    for v in &violations {
        let entry = PyDict::new(py);
        entry.set_item("rule", v.rule.to_string())?;
        entry.set_item("message", &v.message)?;
        entry.set_item("text", v.to_string())?;
        out.append(entry)?;
    }
    Ok(out)
}

fn solution_file(source: &Source) -> PyResult<SolutionFile> {
    let text = source.text()?;
    serde_json::from_str(&text).map_err(|e| {
        let name = source.name().map_or(String::new(), |n| format!("{n}: "));
        PyValueError::new_err(format!("{name}not an itags-solution/1 file: {e}"))
    })
}

/// Schedules a given allocation (a dict from task names to lists of robot
/// names, as an allocation file holds) and returns the
/// `itags-solution/1` document, as `itags schedule` writes it.
#[pyfunction]
#[pyo3(signature = (problem, allocation, *, planner=None, seed=None))]
fn schedule<'py>(
    py: Python<'py>,
    problem: &Bound<'py, PyAny>,
    allocation: &Bound<'py, PyAny>,
    planner: Option<&str>,
    seed: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    use itags::motion::Motion;
    use itags::schedule::solution::allocation_solution;
    let problem = input::problem_warned(py, &source(problem, "problem")?)?;
    let planner = named::<PlannerKind>(planner, "planner")?;
    let seed = whole(seed, "seed", 0)?;
    let text = source(allocation, "allocation")?.text()?;
    let alloc = read_allocation(&problem, &text).map_err(|e| {
        PyValueError::new_err(match e {
            AllocationError::Names(errors) => errors.join("\n"),
            e => e.to_string(),
        })
    })?;
    let (kind, seed) = problem.solver_options().motion(planner, seed);
    let text = run::detached(
        py,
        || {},
        || {
            let motion = Motion::new(&problem, kind, seed);
            to_pretty_json(&allocation_solution(&problem, &motion, &alloc, kind, seed))
        },
    )?;
    from_json(py, &text)
}

/// Plans one path for a species between two points, each an `(x, y)` pair
/// or the name of one of the problem's places. Returns the document
/// `itags path` prints: `status` "ok" with `length` and `path`, or the
/// kind of failure and a `message`.
#[pyfunction]
#[pyo3(signature = (problem, species, start, goal, *, planner=None, seed=None))]
fn path<'py>(
    py: Python<'py>,
    problem: &Bound<'py, PyAny>,
    species: &str,
    start: &Bound<'py, PyAny>,
    goal: &Bound<'py, PyAny>,
    planner: Option<&str>,
    seed: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let problem = input::problem_warned(py, &source(problem, "problem")?)?;
    let sid = problem
        .species_named(species)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let ends = (point(&problem, start)?, point(&problem, goal)?);
    let choice = problem.solver_options().motion(
        named::<PlannerKind>(planner, "planner")?,
        whole(seed, "seed", 0)?,
    );
    let (_, doc) = run::detached(
        py,
        || {},
        || itags::motion::path_document(&problem, sid, ends, choice),
    )?;
    from_json(py, &to_pretty_json(&doc))
}

fn point(problem: &itags::Problem, value: &Bound<'_, PyAny>) -> PyResult<Point> {
    if let Ok(name) = value.extract::<String>() {
        return match problem.place_point(&name) {
            Some(p) => Ok(p),
            None => Err(PyValueError::new_err(format!(
                "\"{name}\" is not a place of the problem; give (x, y) or a place's name"
            ))),
        };
    }
    match value.extract::<(f64, f64)>() {
        Ok((x, y)) if x.is_finite() && y.is_finite() => Ok(Point::new(x, y)),
        _ => Err(PyValueError::new_err(format!(
            "{} is neither (x, y) nor a place of the problem",
            value.repr()?
        ))),
    }
}

/// Generates `count` (default 1) problems of a domain ("icra2021",
/// "emergency", "mrta") from seeds `seed` (default 0), `seed + 1`, ...: a
/// list of `itags-problem/1` dicts, as `itags generate` writes them. `robots` and `tasks` are a
/// number or a `(low, high)` range; `map` is "blocks", "city" or the path
/// of a RoboCup map (`.gml`), `scale` the RoboCup map's metres per unit.
/// icra2021 takes `roof_survivors` (the share of survivors on roofs, where
/// only aerial robots reach them); mrta takes `skills`, `precedence` (the
/// number of random precedence pairs) and `return_depot`.
#[pyfunction]
#[pyo3(signature = (domain, count=None, seed=None, robots=None, tasks=None, map=None, *, scale=None,
    roof_survivors=None, skills=None, precedence=None, return_depot=false))]
#[allow(clippy::too_many_arguments)]
fn generate<'py>(
    py: Python<'py>,
    domain: &str,
    count: Option<&Bound<'py, PyAny>>,
    seed: Option<&Bound<'py, PyAny>>,
    robots: Option<&Bound<'py, PyAny>>,
    tasks: Option<&Bound<'py, PyAny>>,
    map: Option<PathBuf>,
    scale: Option<f64>,
    roof_survivors: Option<f64>,
    skills: Option<&Bound<'py, PyAny>>,
    precedence: Option<&Bound<'py, PyAny>>,
    return_depot: bool,
) -> PyResult<Bound<'py, PyList>> {
    let domain = named::<Domain>(Some(domain), "domain")?.expect("given");
    let robots = range(robots, "robots")?;
    let tasks = range(tasks, "tasks")?;
    let map_name = map.map(|m| m.display().to_string());
    let map = MapKind::named(map_name.as_deref().unwrap_or("blocks"), scale)
        .map_err(|e| PyValueError::new_err(format!("map: {e}")))?;
    let options = DomainOptions {
        roof_survivors,
        skills: whole(skills, "skills", 1)?.map(size),
        precedence: whole(precedence, "precedence", 0)?.map(size),
        return_depot,
    };
    let generator = Generator::new(domain, robots, tasks, map)
        .with_options(&options)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    generator
        .check()
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let count = whole(count, "count", 1)?.unwrap_or(1);
    let seed = whole(seed, "seed", 0)?.unwrap_or(0);
    let end = seed.checked_add(count).ok_or_else(|| {
        PyValueError::new_err(format!("seed {seed} + count {count} is past the last seed"))
    })?;
    let texts = run::detached(
        py,
        || {},
        || {
            (seed..end)
                .map(|s| {
                    let file = generator.generate(s);
                    itags::Problem::from_file(&file, None)
                        .map(|_| to_pretty_json(&file))
                        .map_err(|r| {
                            format!("generated problem {s} is invalid:\n{}", r.render(None))
                        })
                })
                .collect::<Result<Vec<String>, String>>()
        },
    )?
    .map_err(PyValueError::new_err)?;
    let out = PyList::empty(py);
    for t in &texts {
        out.append(from_json(py, t)?)?;
    }
    Ok(out)
}

/// A count as large as fits.
fn size(n: u64) -> usize {
    usize::try_from(n).unwrap_or(usize::MAX)
}

/// `robots` or `tasks`: N or (LO, HI), both at least 1.
fn range(
    value: Option<&Bound<'_, PyAny>>,
    what: &str,
) -> PyResult<Option<std::ops::RangeInclusive<usize>>> {
    let Some(value) = value else {
        return Ok(None);
    };
    let (lo, hi) = match value.extract::<usize>() {
        Ok(n) => (n, n),
        Err(_) => value.extract::<(usize, usize)>().map_err(|_| {
            PyValueError::new_err(format!("{what}: give N or (LO, HI), e.g. (6, 12)"))
        })?,
    };
    if lo == 0 || lo > hi {
        return Err(PyValueError::new_err(format!(
            "{what}: ({lo}, {hi}) is not a range of at least 1, e.g. (6, 12)"
        )));
    }
    Ok(Some(lo..=hi))
}

/// Draws a problem, and a solution's paths and Gantt chart when given.
/// With `path` None, returns the SVG text; else writes the picture there
/// (`.svg`, or `.png` rasterised at `scale` pixels per SVG unit) and
/// returns None. A solution that claims to be solved but fails
/// verification is refused (a ValueError) unless `force`.
#[pyfunction]
#[pyo3(signature = (problem, solution=None, path=None, scale=1.0, *, force=false))]
fn render<'py>(
    py: Python<'py>,
    problem: &Bound<'py, PyAny>,
    solution: Option<&Bound<'py, PyAny>>,
    path: Option<PathBuf>,
    scale: f32,
    force: bool,
) -> PyResult<Option<String>> {
    let problem = input::problem_warned(py, &source(problem, "problem")?)?;
    let solution = solution
        .map(|s| solution_file(&source(s, "solution")?))
        .transpose()?;
    if let Some(s) = &solution {
        if let Some(why) = itags::render::misleading(&problem, s) {
            if !force {
                return Err(PyValueError::new_err(format!(
                    "{why}; call itags.verify to see them, or pass force=True to draw it anyway"
                )));
            }
        }
    }
    let svg = run::detached(
        py,
        || {},
        || itags::render::svg(&problem, solution.as_ref()),
    )?;
    let Some(path) = path else {
        return Ok(Some(svg));
    };
    let bytes = match itags::render::PictureKind::of(&path) {
        Some(itags::render::PictureKind::Png) => {
            run::detached(py, || {}, || itags::render::png(&svg, scale))?
                .map_err(|e| PyValueError::new_err(e.to_string()))?
                .bytes
        }
        Some(itags::render::PictureKind::Svg) => svg.into_bytes(),
        None => {
            return Err(PyValueError::new_err(format!(
                "{}: name the picture .svg or .png",
                path.display()
            )));
        }
    };
    std::fs::write(&path, bytes).map_err(|e| {
        pyo3::exceptions::PyOSError::new_err(format!("cannot write {}: {e}", path.display()))
    })?;
    Ok(None)
}

/// Runs one configuration on a problem as `itags experiment` does, and
/// returns its record: the dict that is a line of a results file, so that
/// `pandas.DataFrame([itags.run(p, c) for p in problems for c in configs])`
/// is the table `read_results` gives for the same runs. `config` is
/// "itags:ALPHA", "sequential", "exact", "cfla", "cfla2" or "ccf"; the
/// limits default to those of `itags experiment` (60 s, 2 million open
/// nodes, 2GiB); `name` names the problem in the record (default: the
/// file's name without `.json`, or the problem's own name).
#[pyfunction]
#[pyo3(name = "run", signature = (problem, config="itags:0.5", *, time_limit=None, open_limit=None,
    memory_limit=None, improve=None, seed=None, name=None))]
#[allow(clippy::too_many_arguments)]
fn run_config<'py>(
    py: Python<'py>,
    problem: &Bound<'py, PyAny>,
    config: &str,
    time_limit: Option<f64>,
    open_limit: Option<&Bound<'py, PyAny>>,
    memory_limit: Option<&Bound<'py, PyAny>>,
    improve: Option<f64>,
    seed: Option<&Bound<'py, PyAny>>,
    name: Option<String>,
) -> PyResult<Bound<'py, PyAny>> {
    use itags::experiment::{Config, RunLimits, run};
    let config =
        Config::parse(config).map_err(|e| PyValueError::new_err(format!("config: {e}")))?;
    let seconds = |what: &str, v: Option<f64>| {
        v.map(|v| {
            itags::problem::ranges::solver_seconds(v)
                .map_err(|e| PyValueError::new_err(format!("{what}: {e}")))
        })
        .transpose()
    };
    let d = RunLimits::default();
    let limits = RunLimits {
        time: seconds("time_limit", time_limit)?.unwrap_or(d.time),
        open: whole(open_limit, "open_limit", 1)?.unwrap_or(d.open),
        memory: bytes(memory_limit)?.or(d.memory),
        improve: seconds("improve", improve)?,
    };
    let seed = whole(seed, "seed", 0)?.unwrap_or(0);
    let source = source(problem, "problem")?;
    let problem = input::problem_warned(py, &source)?;
    let name = name.unwrap_or_else(|| match &source {
        Source::File(path) => path.file_stem().map_or(problem.name().to_string(), |s| {
            s.to_string_lossy().into_owned()
        }),
        _ => problem.name().to_string(),
    });
    let cancel = Cancel::new();
    let record = run::detached(
        py,
        || cancel.cancel(),
        || {
            let r = run(
                &name,
                &problem,
                &config,
                (limits, seed),
                Some(cancel.clone()),
            );
            serde_json::to_string(&r)
        },
    )?
    .map_err(|e| PyValueError::new_err(e.to_string()))?;
    from_json(py, &record)
}

/// The records of an experiment's results file (JSON lines, as `itags
/// experiment` writes), each a dict; `pandas.DataFrame(read_results(p))`
/// makes a table of them. A line that is not a record is skipped with a
/// warning naming its file and line, as `itags report` does.
#[pyfunction]
fn read_results<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyList>> {
    let text = input::read(&path)?;
    let name = path.display().to_string();
    let results = itags::experiment::read_results(&name, &text);
    let warn = py.import("warnings")?.getattr("warn")?;
    for d in &results.damaged {
        warn.call1((format!("{}:{}: {}", d.file, d.line, d.why),))?;
    }
    let out = PyList::empty(py);
    for r in &results.records {
        let text =
            serde_json::to_string(r).map_err(|e| PyValueError::new_err(format!("{name}: {e}")))?;
        out.append(from_json(py, &text)?)?;
    }
    Ok(out)
}

/// Sets the cap on the size of every file read from now on (problems,
/// solutions, maps, results files), in bytes or as text such as "4GiB"; a
/// larger file is refused with an `OSError` before it is read. The default
/// is 1 GiB, as on the command line (`--max-file-size`). Returns the cap
/// that was in force.
#[pyfunction]
fn set_max_file_size(size: &Bound<'_, PyAny>) -> PyResult<u64> {
    let bytes = itags::solve::parse_bytes(&text_of(size)?)
        .map_err(|e| PyValueError::new_err(format!("set_max_file_size: {e}")))?;
    let before = itags::files::max_file_size();
    itags::files::set_max_file_size(bytes);
    Ok(before)
}

/// A document (a problem, a solution, any JSON value) as the text the
/// command line writes: the same layout, byte for byte.
#[pyfunction]
fn to_json(document: &Bound<'_, PyAny>) -> PyResult<String> {
    let text = input::json_text(document)?;
    let value: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(to_pretty_json(&value))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("ValidationError", m.py().get_type::<ValidationError>())?;
    m.add("ProblemWarning", m.py().get_type::<ProblemWarning>())?;
    m.add_function(wrap_pyfunction!(solve, m)?)?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    m.add_function(wrap_pyfunction!(verify, m)?)?;
    m.add_function(wrap_pyfunction!(schedule, m)?)?;
    m.add_function(wrap_pyfunction!(path, m)?)?;
    m.add_function(wrap_pyfunction!(generate, m)?)?;
    m.add_function(wrap_pyfunction!(render, m)?)?;
    m.add_function(wrap_pyfunction!(run_config, m)?)?;
    m.add_function(wrap_pyfunction!(read_results, m)?)?;
    m.add_function(wrap_pyfunction!(set_max_file_size, m)?)?;
    m.add_function(wrap_pyfunction!(to_json, m)?)?;
    Ok(())
}
