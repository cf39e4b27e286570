//! `import mrta` against the published benchmark's MILP optima, against the
//! generator it shares its builder with, and on broken sources.

use std::path::PathBuf;

use itags::domain::import::mrta::import;
use itags::domain::mrta::{Mrta, MrtaInstance};
use itags::problem::Problem;
use itags::solution::verify;
use itags::solve::{Algorithm, SolveOptions, Solver, Status};
use serde_json::{Value, json};

fn data() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/mrta-benchmark")
}

#[test]
fn exact_finds_the_published_milp_optimum_of_imported_instances() {
    let optima: serde_json::Map<String, Value> =
        serde_json::from_str(&std::fs::read_to_string(data().join("optima.json")).unwrap())
            .unwrap();
    assert_eq!(optima.len(), 3);
    for (name, optimum) in &optima {
        let text = std::fs::read_to_string(data().join(format!("{name}.json"))).unwrap();
        let imported = import(&text, name).unwrap();
        assert!(imported.warnings.is_empty(), "{:?}", imported.warnings);
        let (p, _) = Problem::from_file(&imported.file, None).unwrap();
        // 8 tasks and the end depot; 3 robots at the start depot.
        assert_eq!((p.robots().len(), p.tasks().len()), (3, 9));
        let options = SolveOptions {
            algorithm: Algorithm::Exact,
            ..SolveOptions::default()
        };
        let o = Solver::new(&p, options).solve();
        assert_eq!(o.status, Status::Solved, "{name}: {:?}", o.reason);
        assert!(verify(&p, &o.solution).is_empty(), "{name}");
        let makespan = o.solution.makespan.unwrap();
        let optimum = optimum.as_f64().unwrap();
        // The published optimum is rounded to 1e-5 s.
        assert!(
            (makespan - optimum).abs() < 2e-5,
            "{name}: exact {makespan}, MILP {optimum}"
        );
        assert_eq!(o.solution.stats["proven_optimal"], true, "{name}");
    }
}

/// `instance` written in the benchmark's form, with `T_t` from `round`.
fn benchmark_form(instance: &MrtaInstance, round: impl Fn(f64) -> f64) -> Value {
    let end = instance.end_depot.expect("an end depot");
    let mut at = vec![instance.depot];
    at.extend(instance.tasks.iter().map(|t| t.at));
    at.push(end);
    let row = |needs: &[(usize, f64)]| -> Vec<f64> {
        let mut r = vec![0.0; instance.skills];
        for &(s, v) in needs {
            r[s] = v;
        }
        r
    };
    let mut r = vec![vec![0.0; instance.skills]];
    r.extend(instance.tasks.iter().map(|t| row(&t.needs)));
    r.push(vec![0.0; instance.skills]);
    let mut durations = vec![0.0];
    durations.extend(instance.tasks.iter().map(|t| t.duration));
    durations.push(0.0);
    json!({
        "Q": instance.robot_skills.iter().map(|h| row(h)).collect::<Vec<_>>(),
        "R": r,
        "T_e": durations,
        "T_t": at.iter().map(|a| at.iter().map(|b| round(a.distance(*b))).collect::<Vec<_>>()).collect::<Vec<_>>(),
        "task_locations": at.iter().map(|p| [p.x, p.y]).collect::<Vec<_>>(),
        "precedence_constraints": instance.precedence.iter().map(|&(a, b)| [a + 1, b + 1]).collect::<Vec<_>>(),
    })
}

#[test]
fn a_generated_instance_written_in_the_benchmark_form_imports_as_the_generated_problem() {
    for seed in 0..20 {
        let params = Mrta {
            robots: 2..=5,
            tasks: 3..=10,
            skills: 4,
            precedence: 4,
            return_depot: true,
        };
        let instance = params.draw(seed);
        let generated = params.generate(seed);
        let text = benchmark_form(&instance, |d| d).to_string();
        let imported = import(&text, &generated.name).unwrap();
        assert!(imported.warnings.is_empty(), "seed {seed}");
        let mut file = imported.file;
        file.description = generated.description.clone();
        assert_eq!(file, generated, "seed {seed}");
    }
}

#[test]
fn rounded_travel_times_are_a_warning_and_other_times_an_error() {
    let instance = Mrta {
        return_depot: true,
        ..Mrta::default()
    }
    .draw(3);
    let rounded = benchmark_form(&instance, f64::round).to_string();
    let imported = import(&rounded, "r").unwrap();
    assert_eq!(imported.warnings.len(), 1);
    assert!(imported.warnings[0].contains("T_t rounds the distances"));
    let doubled = benchmark_form(&instance, |d| 2.0 * d + 1.0).to_string();
    let e = import(&doubled, "d").unwrap_err();
    assert_eq!(e.entry, "T_t[0][0]");
    assert!(e.message.contains("apart"), "{e}");
}

/// A change to a source.
type Mutation = Box<dyn Fn(&mut Value)>;

#[test]
fn a_broken_source_names_the_entry_at_fault() {
    let instance = Mrta {
        return_depot: true,
        ..Mrta::default()
    }
    .draw(1);
    let good = benchmark_form(&instance, |d| d);
    let cases: Vec<(Mutation, &str, &str)> = vec![
        (
            Box::new(|v| v["Q"][1][2] = json!(-1)),
            "Q[1][2]",
            "must be 0 or more",
        ),
        (
            Box::new(|v| v["R"][0][0] = json!(1)),
            "R[0]",
            "depot row must need nothing",
        ),
        (
            Box::new(|v| v["R"][3] = json!([1, 0])),
            "R[3]",
            "has 2 entries",
        ),
        (
            Box::new(|v| v["T_e"] = json!([0, 1])),
            "T_e",
            "R has 10 rows",
        ),
        (Box::new(|v| v["T_e"][9] = json!(5)), "T_e", "depots"),
        (
            Box::new(|v| v["precedence_constraints"] = json!([[0, 3]])),
            "precedence_constraints[0]",
            "from 1 to 8",
        ),
        (
            Box::new(|v| v["task_locations"][2] = json!([1])),
            "task_locations[2]",
            "expected [x, y]",
        ),
        (
            Box::new(|v| {
                v.as_object_mut().unwrap().remove("T_t");
            }),
            "T_t",
            "missing",
        ),
        (Box::new(|v| v["T_x"] = json!(1)), "T_x", "unknown key"),
    ];
    for (mutate, entry, needle) in cases {
        let mut v = good.clone();
        mutate(&mut v);
        let e = import(&v.to_string(), "x").unwrap_err();
        assert_eq!(e.entry, entry, "{e}");
        assert!(e.message.contains(needle), "{e}");
    }
    assert_eq!(import("[1]", "x").unwrap_err().entry, "(document)");
}
