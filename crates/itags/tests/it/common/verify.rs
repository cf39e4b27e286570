//! The verifier's test helpers: hand-written problems and solutions as
//! JSON, and assertions on the violations they give.
#![allow(dead_code)] // each test file uses what it needs

use itags::problem::Problem;
use itags::solution::SolutionFile;
use itags::solution::verify::{Rule, Violation, verify};
use serde_json::Value;

pub fn problem(v: &Value) -> Problem {
    match Problem::parse(&v.to_string(), None) {
        Ok((p, _)) => p,
        Err(report) => panic!("test problem is invalid: {report:?}"),
    }
}

pub fn solution(v: &Value) -> SolutionFile {
    serde_json::from_value(v.clone()).expect("test solution reads")
}

pub fn check(p: &Problem, s: &Value) -> Vec<Violation> {
    verify(p, &solution(s))
}

pub fn show(v: &[Violation]) -> String {
    v.iter().map(|x| format!("  {x}\n")).collect()
}

#[track_caller]
pub fn expect_valid(p: &Problem, s: &Value) {
    let v = check(p, s);
    assert!(v.is_empty(), "expected no violation, got:\n{}", show(&v));
}

/// Every violation is of `rule`, there is at least one, and the messages
/// together contain every needle.
#[track_caller]
pub fn expect_only(p: &Problem, s: &Value, rule: Rule, needles: &[&str]) -> Vec<Violation> {
    let v = check(p, s);
    assert!(!v.is_empty(), "expected a {rule} violation, got none");
    assert!(
        v.iter().all(|x| x.rule == rule),
        "expected only {rule} violations, got:\n{}",
        show(&v)
    );
    let text = show(&v);
    for n in needles {
        assert!(text.contains(n), "{text:?} does not contain {n:?}");
    }
    v
}

pub fn task<'a>(s: &'a mut Value, name: &str) -> &'a mut Value {
    s["tasks"]
        .as_array_mut()
        .unwrap()
        .iter_mut()
        .find(|t| t["name"] == name)
        .unwrap_or_else(|| panic!("no task {name}"))
}

pub fn leg<'a>(s: &'a mut Value, robot: &str, k: usize) -> &'a mut Value {
    let r = s["robots"]
        .as_array_mut()
        .unwrap()
        .iter_mut()
        .find(|r| r["name"] == robot)
        .unwrap_or_else(|| panic!("no robot {robot}"));
    &mut r["legs"][k]
}
