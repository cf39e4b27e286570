//! Pictures a person can read: every robot, task and place is named in
//! text, no two names cover each other, robots whose colour repeats are
//! named beside their paths, and task names sit on the Gantt bars they fit.

use crate::common;

use itags::domain::{Domain, Generator, MapKind, RobocupMapFile, icra2021::Icra2021};
use itags::problem::Problem;
use itags::render::PALETTE;
use itags::solution::SolutionFile;
use itags::solve::{SolveOptions, Solver};

/// A `<text>` element: its class, position, font size and content.
#[derive(Debug)]
struct Text {
    class: String,
    x: f64,
    y: f64,
    size: f64,
    content: String,
}

fn attribute(tag: &str, name: &str) -> Option<String> {
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    Some(tag[start..start + tag[start..].find('"')?].to_string())
}

/// Every `<text>` of an SVG (font size 10 unless set).
fn texts(svg: &str) -> Vec<Text> {
    svg.match_indices("<text ")
        .map(|(i, _)| {
            let rest = &svg[i..];
            let open = rest.find('>').unwrap();
            let tag = &rest[..open];
            let content = &rest[open + 1..rest.find("</text>").unwrap()];
            let number = |name: &str| attribute(tag, name).map(|v| v.parse::<f64>().unwrap());
            Text {
                class: attribute(tag, "class").unwrap_or_default(),
                x: number("x").unwrap_or(0.0),
                y: number("y").unwrap_or(0.0),
                size: number("font-size").unwrap_or(10.0),
                content: content
                    .replace("&lt;", "<")
                    .replace("&gt;", ">")
                    .replace("&quot;", "\"")
                    .replace("&amp;", "&"),
            }
        })
        .collect()
}

/// The box a start-anchored text takes: 0.6 em a character, from 0.8 em
/// above its baseline to 0.25 em below.
fn text_box(t: &Text) -> [f64; 4] {
    let w = 0.6 * t.size * t.content.chars().count() as f64;
    [t.x, t.y - 0.8 * t.size, t.x + w, t.y + 0.25 * t.size]
}

fn overlaps(a: [f64; 4], b: [f64; 4]) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

/// The map area: the background rectangle after the 20-unit margin.
fn map_area(svg: &str) -> [f64; 4] {
    let tag = svg
        .lines()
        .find(|l| l.contains(r##"fill="#f7f7f2""##))
        .unwrap();
    let n = |name| attribute(tag, name).unwrap().parse::<f64>().unwrap();
    [20.0, 20.0, 20.0 + n("width"), 20.0 + n("height")]
}

/// Checks the names on the map of `svg`: robots, tasks and shown places
/// each once, inside the map, no two boxes meeting.
fn check_names(p: &Problem, svg: &str) -> Vec<Text> {
    let labels: Vec<Text> = texts(svg)
        .into_iter()
        .filter(|t| t.class == "label")
        .collect();
    let named = |name: &str| labels.iter().filter(|t| t.content == name).count();
    for r in p.robots() {
        assert!(named(&r.name) >= 1, "robot {} is not named", r.name);
    }
    for t in p.tasks() {
        assert_eq!(named(&t.name), 1, "task {}", t.name);
    }
    for pl in p
        .places()
        .iter()
        .filter(|pl| !pl.from_map || p.places().len() < 40)
    {
        assert_eq!(named(&pl.name), 1, "place {}", pl.name);
    }
    let area = map_area(svg);
    for (i, a) in labels.iter().enumerate() {
        let ab = text_box(a);
        assert!(
            ab[0] >= area[0] && ab[1] >= area[1] && ab[2] <= area[2] && ab[3] <= area[3],
            "{a:?} is outside the map {area:?}"
        );
        for b in &labels[i + 1..] {
            assert!(!overlaps(ab, text_box(b)), "{a:?} covers {b:?}");
        }
    }
    labels
}

fn solve(p: &Problem) -> SolutionFile {
    let outcome = Solver::new(p, SolveOptions::default()).solve();
    assert!(itags::verify(p, &outcome.solution).is_empty());
    outcome.solution
}

#[test]
fn names_on_the_robocup_map_do_not_cover_each_other() {
    let path = common::robocup_test_map();
    let map = || MapKind::Robocup(RobocupMapFile::load(&path, 1.0).unwrap());
    // The emergency problem puts five civilians on one spot, whose names
    // were once drawn on top of each other; drawn without a solution.
    let emergency = Generator::new(Domain::Emergency, None, None, map()).generate(0);
    let (p, _) = Problem::from_file(&emergency, None).unwrap();
    let svg = itags::render::svg(&p, None);
    let labels = check_names(&p, &svg);
    assert!(labels.iter().any(|t| t.content == "civilian-1"));
    assert!(!svg.contains("schedule (makespan"));
    // An icra2021 problem on the same map, with its solution.
    let icra = Generator::new(Domain::Icra2021, None, None, map()).generate(0);
    let (p, _) = Problem::from_file(&icra, None).unwrap();
    check_names(&p, &itags::render::svg(&p, Some(&solve(&p))));
}

#[test]
fn names_of_25_robots_and_40_tasks_do_not_cover_each_other() {
    // All 25 robots start at one hangar, and most tasks share a site.
    let g = Icra2021 {
        robots: 25..=25,
        tasks: 40..=40,
        ..Icra2021::default()
    };
    let (p, _) = Problem::from_file(&g.generate(0), None).unwrap();
    check_names(&p, &itags::render::svg(&p, None));
    check_names(&p, &itags::render::svg(&p, Some(&solve(&p))));
}

#[test]
fn robots_past_the_palette_are_named_beside_their_paths() {
    // 26 robots in a row, each with a task straight ahead: every robot
    // travels, and the last two share colours with the first two.
    let n = PALETTE.len() + 2;
    let robots: Vec<String> = (0..n)
        .map(|i| {
            format!(
                r#"{{"name": "r-{i}", "species": "car", "at": [{}, 0]}}"#,
                10 * i
            )
        })
        .collect();
    let tasks: Vec<String> = (0..n)
        .map(|i| {
            format!(
                r#"{{"name": "t-{i}", "from": [{}, 50], "duration": 10, "requires": {{"t": 1}}}}"#,
                10 * i
            )
        })
        .collect();
    let text = format!(
        r#"{{"format": "itags-problem/1", "name": "row", "traits": ["t"],
            "species": [{{"name": "car", "space": "ground", "speed": 10, "radius": 0, "traits": {{"t": 1}}}}],
            "robots": [{}], "tasks": [{}], "map": "open"}}"#,
        robots.join(", "),
        tasks.join(", ")
    );
    let (p, _) = Problem::parse(&text, None).unwrap_or_else(|r| panic!("{}", r.render(None)));
    let s = solve(&p);
    let labels = check_names(&p, &itags::render::svg(&p, Some(&s)));
    let travels = |name: &str| {
        s.robots
            .iter()
            .flatten()
            .any(|r| r.name == name && r.legs.iter().any(|l| l.path.len() > 1))
    };
    let mut checked = 0;
    for (i, r) in p.robots().iter().enumerate() {
        let count = labels.iter().filter(|t| t.content == r.name).count();
        match (i >= PALETTE.len(), travels(&r.name)) {
            (true, true) => {
                assert_eq!(count, 2, "{} at its start and on its path", r.name);
                checked += 1;
            }
            _ => assert_eq!(count, 1, "{}", r.name),
        }
    }
    assert!(checked >= 1, "no robot past the palette travels");
}

#[test]
fn task_names_sit_on_the_bars_they_fit_and_never_beyond_the_next() {
    let path = std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/small.json"
    ));
    let (p, _) = Problem::load(path).unwrap();
    let svg = itags::render::svg(&p, Some(&solve(&p)));
    let lines: Vec<&str> = svg.lines().collect();
    let (mut inside, mut outside) = (0, 0);
    for (k, line) in lines.iter().enumerate() {
        if !line.starts_with(r#"<rect class="task-bar""#) {
            continue;
        }
        let n = |name| attribute(line, name).unwrap().parse::<f64>().unwrap();
        let (x, w) = (n("x"), n("width"));
        let Some(label) = lines
            .get(k + 1)
            .filter(|l| l.contains(r#"class="bar-label"#))
            .map(|l| texts(l).remove(0))
        else {
            continue;
        };
        let width = 0.6 * label.size * label.content.chars().count() as f64;
        if label.class == "bar-label" {
            // Centred (to the written precision), and 2 units clear of
            // either end.
            assert!((label.x - (x + w / 2.0)).abs() <= 0.02, "{label:?}");
            assert!(width + 4.0 <= w + 1e-9, "{label:?} in a bar {w} wide");
            inside += 1;
        } else {
            assert!(label.x >= x + w, "{label:?}");
            // Before the next bar of the row, if any.
            let next = lines[k + 2..]
                .iter()
                .take_while(|l| !l.contains("<text x="))
                .find(|l| l.starts_with(r#"<rect class="task-bar""#));
            if let Some(next) = next {
                let x = attribute(next, "x").unwrap().parse::<f64>().unwrap();
                assert!(label.x + width <= x, "{label:?} runs into the bar at {x}");
            }
            outside += 1;
        }
    }
    assert!(inside >= 5, "{inside} names inside bars");
    assert!(outside >= 1, "{outside} names after bars");
    // The legend explains markers and bars.
    let legend: Vec<String> = texts(&svg)
        .into_iter()
        .filter(|t| t.class == "legend")
        .map(|t| t.content)
        .collect();
    for entry in [
        "firetruck",
        "ambulance",
        "drone",
        "task site",
        "travel path",
        "travel",
        "makespan",
    ] {
        assert!(
            legend.iter().any(|l| l == entry),
            "{entry} not in {legend:?}"
        );
    }
}
