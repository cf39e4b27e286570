//! The published multi-robot task allocation benchmark form (a JSON object
//! of matrices, as in datasets of MILP-solved instances):
//!
//! - `Q`: robots x skills, what each robot has (0/1 in the benchmark);
//! - `R`: (M + 2) x skills, what each task needs; rows 0 and M + 1 are the
//!   start and end depots and need nothing;
//! - `T_e`: M + 2 execution times (0 at the depots);
//! - `T_t`: (M + 2) x (M + 2) travel times, the straight-line distances
//!   between the locations (speed 1), often rounded;
//! - `task_locations`: M + 2 points `[x, y]`;
//! - `precedence_constraints`: pairs `[j, k]` of task rows (1 to M): task j
//!   ends before task k starts.
//!
//! The problem is [`MrtaInstance::to_file`]'s: robots `robot-k` start at
//! the first depot and end at the second (the `end-depot` task after all
//! others, which the whole team attends), tasks `task-i` are rows i of `R`,
//! robots travel at speed 1 in straight lines on an open map. A coalition
//! meets a need when its members' amounts add up to it, which for 0/1
//! skills is the benchmark's "some member has the skill". `itags` computes
//! travel from the locations; where `T_t` differs from the distances (by
//! rounding), the import says so in a warning.
//!
//! ```
//! let text = r#"{"Q": [[1, 0], [0, 1]], "R": [[0, 0], [1, 1], [0, 0]],
//!   "T_e": [0, 60, 0], "T_t": [[0, 5, 10], [5, 0, 5], [10, 5, 0]],
//!   "task_locations": [[0, 0], [3, 4], [6, 8]], "precedence_constraints": []}"#;
//! let imported = itags::domain::import::mrta::import(text, "tiny").unwrap();
//! let (p, _) = itags::problem::Problem::from_file(&imported.file, None).unwrap();
//! // One task and the end depot, which both robots attend after it.
//! assert_eq!(p.tasks().len(), 2);
//! assert!(imported.warnings.is_empty());
//! ```

use serde_json::Value;

use super::read::{array, non_negative};
use super::{ImportError, Imported};
use crate::domain::mrta::{MrtaInstance, MrtaTask};
use crate::geometry::Point;

/// `T_t` entries that differ from the distance by more than this are not
/// the benchmark's rounding of it: the import refuses them.
const ROUNDING: f64 = 0.5 + 1e-9;

/// Reads the benchmark's JSON `text` into a problem named `name`.
pub fn import(text: &str, name: &str) -> Result<Imported, ImportError> {
    let doc: Value = serde_json::from_str(text)
        .map_err(|e| ImportError::new("(document)", format!("not JSON: {e}")))?;
    let Value::Object(map) = &doc else {
        return Err(ImportError::new(
            "(document)",
            "expected a JSON object with Q, R, T_e, T_t, task_locations, precedence_constraints",
        ));
    };
    let known = [
        "Q",
        "R",
        "T_e",
        "T_t",
        "task_locations",
        "precedence_constraints",
    ];
    if let Some(k) = map.keys().find(|k| !known.contains(&k.as_str())) {
        return Err(ImportError::new(
            k.as_str(),
            format!("unknown key; the form has {}", known.join(", ")),
        ));
    }
    let field = |key: &str| {
        map.get(key)
            .ok_or_else(|| ImportError::new(key, "missing; the benchmark form needs it"))
    };
    let q = matrix(field("Q")?, "Q")?;
    let r = matrix(field("R")?, "R")?;
    let skills = width(&q, "Q")?;
    if q.is_empty() {
        return Err(ImportError::new("Q", "no robots"));
    }
    if width(&r, "R")? != skills || r.len() < 2 {
        return Err(ImportError::new(
            "R",
            format!(
                "must have M + 2 rows (the depots first and last) of {skills} skills, as Q has"
            ),
        ));
    }
    let rows = r.len();
    let durations = vector(field("T_e")?, "T_e", rows)?;
    let locations = points(field("task_locations")?, rows)?;
    let travel = matrix(field("T_t")?, "T_t")?;
    let precedence = pairs(field("precedence_constraints")?, rows - 2)?;
    for (entry, value) in [
        ("R[0]", &r[0]),
        (&format!("R[{}]", rows - 1)[..], &r[rows - 1]),
    ] {
        if value.iter().any(|&v| v != 0.0) {
            return Err(ImportError::new(entry, "a depot row must need nothing"));
        }
    }
    if durations[0] != 0.0 || durations[rows - 1] != 0.0 {
        return Err(ImportError::new(
            "T_e",
            "the depots (first and last entries) must take 0 s",
        ));
    }
    let warnings = check_travel(&travel, &locations)?;
    let needs = |row: &[f64]| -> Vec<(usize, f64)> {
        row.iter()
            .enumerate()
            .filter(|&(_, &v)| v > 0.0)
            .map(|(s, &v)| (s, v))
            .collect()
    };
    let instance = MrtaInstance {
        skills,
        depot: locations[0],
        robot_skills: q.iter().map(|row| needs(row)).collect(),
        tasks: (1..rows - 1)
            .map(|i| MrtaTask {
                at: locations[i],
                needs: needs(&r[i]),
                duration: durations[i],
            })
            .collect(),
        precedence,
        end_depot: Some(locations[rows - 1]),
    };
    let description = format!(
        "Imported from the multi-robot task allocation benchmark form ({} robots, {} tasks, \
         {skills} skills); speed 1, straight lines, robots end at end-depot",
        q.len(),
        rows - 2
    );
    Ok(Imported {
        file: instance.to_file(name, &description),
        warnings,
    })
}

/// Rows of non-negative numbers (rows of any length; see [`width`]).
fn matrix(v: &Value, entry: &str) -> Result<Vec<Vec<f64>>, ImportError> {
    array(v, entry)?
        .iter()
        .enumerate()
        .map(|(i, row)| {
            array(row, &format!("{entry}[{i}]"))?
                .iter()
                .enumerate()
                .map(|(j, x)| non_negative(x, &format!("{entry}[{i}][{j}]")))
                .collect()
        })
        .collect()
}

/// The common row length of `m` (at least 1).
fn width(m: &[Vec<f64>], entry: &str) -> Result<usize, ImportError> {
    let w = m.first().map_or(0, Vec::len);
    if let Some(i) = m.iter().position(|row| row.len() != w) {
        return Err(ImportError::new(
            format!("{entry}[{i}]"),
            format!("has {} entries, row 0 has {w}", m[i].len()),
        ));
    }
    if w == 0 && !m.is_empty() {
        return Err(ImportError::new(entry, "rows must not be empty"));
    }
    Ok(w)
}

/// `len` non-negative numbers.
fn vector(v: &Value, entry: &str, len: usize) -> Result<Vec<f64>, ImportError> {
    let items = array(v, entry)?;
    if items.len() != len {
        return Err(ImportError::new(
            entry,
            format!("has {} entries; R has {len} rows", items.len()),
        ));
    }
    items
        .iter()
        .enumerate()
        .map(|(i, x)| non_negative(x, &format!("{entry}[{i}]")))
        .collect()
}

/// `task_locations`: `len` points.
fn points(v: &Value, len: usize) -> Result<Vec<Point>, ImportError> {
    let items = array(v, "task_locations")?;
    if items.len() != len {
        return Err(ImportError::new(
            "task_locations",
            format!("has {} points; R has {len} rows", items.len()),
        ));
    }
    items
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let entry = format!("task_locations[{i}]");
            let xy = array(p, &entry)?;
            match xy.iter().map(Value::as_f64).collect::<Option<Vec<f64>>>() {
                Some(c) if c.len() == 2 && c.iter().all(|x| x.is_finite()) => {
                    Ok(Point::new(c[0], c[1]))
                }
                _ => Err(ImportError::new(entry, "expected [x, y]")),
            }
        })
        .collect()
}

/// `precedence_constraints`: pairs of task rows 1 to `tasks`, as indices
/// from 0 of the tasks.
fn pairs(v: &Value, tasks: usize) -> Result<Vec<(usize, usize)>, ImportError> {
    array(v, "precedence_constraints")?
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let entry = format!("precedence_constraints[{i}]");
            let rows: Option<Vec<u64>> = array(p, &entry)?.iter().map(Value::as_u64).collect();
            match rows.as_deref() {
                Some(&[a, b])
                    if a != b
                        && (1..=tasks as u64).contains(&a)
                        && (1..=tasks as u64).contains(&b) =>
                {
                    Ok((a as usize - 1, b as usize - 1))
                }
                _ => Err(ImportError::new(
                    entry,
                    format!("expected [j, k], two different task rows from 1 to {tasks}"),
                )),
            }
        })
        .collect()
}

/// Warnings where `T_t` rounds the distances between the locations; an
/// error where it is not a rounding of them.
fn check_travel(travel: &[Vec<f64>], at: &[Point]) -> Result<Vec<String>, ImportError> {
    let n = at.len();
    if travel.len() != n || travel.iter().any(|row| row.len() != n) {
        return Err(ImportError::new(
            "T_t",
            format!("must be {n} x {n}, a row and a column per row of R"),
        ));
    }
    let mut worst: Option<(f64, usize, usize)> = None;
    for (i, row) in travel.iter().enumerate() {
        for (j, &t) in row.iter().enumerate() {
            let d = at[i].distance(at[j]);
            let off = (t - d).abs();
            if off > ROUNDING {
                return Err(ImportError::new(
                    format!("T_t[{i}][{j}]"),
                    format!(
                        "is {t}, but task_locations {i} and {j} are {d} apart; itags plans \
                         travel at speed 1 from the locations and cannot keep other times"
                    ),
                ));
            }
            if off > 1e-9 && worst.is_none_or(|(w, _, _)| off > w) {
                worst = Some((off, i, j));
            }
        }
    }
    Ok(worst
        .map(|(off, i, j)| {
            vec![format!(
                "T_t rounds the distances between task_locations (by up to {off:.3} s, at \
                 T_t[{i}][{j}]); itags uses the exact distances, so makespans may differ from \
                 the source's by that much per leg"
            )]
        })
        .unwrap_or_default())
}
