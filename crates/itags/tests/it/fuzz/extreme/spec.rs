//! The generator of tests/it/fuzz/extreme.rs: problems as proptest values
//! ([`Spec`], drawn by [`spec`]), written as `itags-problem/1` JSON.

use itags::problem::ranges;
use proptest::prelude::*;
use serde_json::{Value, json};

/// A shape in the unit square, scaled onto the map's bounds.
#[derive(Clone, Debug)]
enum Shape {
    /// Clipped to the unit square, so it may touch the bounds.
    Rect { x: f64, y: f64, w: f64, h: f64 },
    /// A triangle `thin` wide at its far end: next to no area.
    Spike {
        x: f64,
        y: f64,
        dx: f64,
        dy: f64,
        thin: f64,
    },
    /// A square with a vertex in the middle of each edge (collinear).
    Collinear { x: f64, y: f64, s: f64 },
    /// Four walls around a square hole `s` wide, `t` thick: whatever
    /// stands inside is closed in.
    Enclosure { x: f64, y: f64, s: f64, t: f64 },
    /// A wall `t` thick across the map at `x`, from the bounds' bottom to
    /// their top, with a gap `gap` wide at `at`: what lies beyond it is
    /// reached through the gap or not at all.
    Wall { x: f64, t: f64, at: f64, gap: f64 },
    /// Invalid: all points on one line.
    ZeroArea { x: f64, y: f64, s: f64 },
    /// Invalid: a point twice.
    Repeated { x: f64, y: f64, s: f64 },
    /// Invalid: two edges cross.
    Bowtie { x: f64, y: f64, s: f64 },
}

impl Shape {
    /// The polygons, in unit coordinates (inside the unit square, on its
    /// edge at 0 and 1).
    fn polygons(&self) -> Vec<Vec<(f64, f64)>> {
        match *self {
            Shape::Rect { x, y, w, h } => {
                let (x, y) = (x.min(1.0 - w), y.min(1.0 - h));
                let (x1, y1) = (x + w, y + h);
                vec![vec![(x, y), (x1, y), (x1, y1), (x, y1)]]
            }
            Shape::Spike { x, y, dx, dy, thin } => {
                let (x, y) = (x.min(1.0 - dx - thin), y.min(1.0 - dy));
                let (x1, y1) = (x + dx, y + dy);
                vec![vec![(x, y), (x1, y1), (x1 + thin, y1)]]
            }
            Shape::Collinear { x, y, s } => {
                let (x, y) = (x.min(1.0 - s), y.min(1.0 - s));
                let (m, e) = (x + s / 2.0, x + s);
                let (my, ey) = (y + s / 2.0, y + s);
                vec![vec![
                    (x, y),
                    (m, y),
                    (e, y),
                    (e, my),
                    (e, ey),
                    (m, ey),
                    (x, ey),
                    (x, my),
                ]]
            }
            Shape::Enclosure { x, y, s, t } => {
                let rect = |x0: f64, y0: f64, x1: f64, y1: f64| {
                    vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
                };
                let (x1, y1) = ((x + s + 2.0 * t).min(1.0), (y + s + 2.0 * t).min(1.0));
                vec![
                    rect(x, y, x1, y + t),
                    rect(x, y1 - t, x1, y1),
                    rect(x, y + t, x + t, y1 - t),
                    rect(x1 - t, y + t, x1, y1 - t),
                ]
            }
            Shape::Wall { x, t, at, gap } => {
                let (x, top) = (x.min(1.0 - t), (at + gap).min(1.0));
                // Pieces shorter than 0.05 are left out (no slivers).
                let mut out = Vec::new();
                if at >= 0.05 {
                    out.push(vec![(x, 0.0), (x + t, 0.0), (x + t, at), (x, at)]);
                }
                if top <= 0.95 {
                    out.push(vec![(x, top), (x + t, top), (x + t, 1.0), (x, 1.0)]);
                }
                out
            }
            Shape::ZeroArea { x, y, s } => vec![vec![(x, y), (x + s, y), (x + 2.0 * s, y)]],
            Shape::Repeated { x, y, s } => {
                vec![vec![(x, y), (x + s, y), (x + s, y), (x, y + s)]]
            }
            Shape::Bowtie { x, y, s } => {
                vec![vec![(x, y), (x + s, y + s), (x + s, y), (x, y + s)]]
            }
        }
    }
}

/// A point of the problem, resolved against the map.
#[derive(Clone, Debug)]
enum At {
    /// In unit coordinates of the bounds (0 and 1: on them).
    Frac(f64, f64),
    /// A vertex of an obstacle polygon.
    Vertex(usize, usize),
    /// The middle of an obstacle edge.
    EdgeMid(usize, usize),
    /// The middle of an enclosure's hole (or of the map).
    Inside,
    /// The place `p0`, by name (the middle of the map when there is none).
    Place,
    /// `d` map units in from the low corner of the bounds (`high`: the
    /// high one), in x and y: a disc of radius `d` touches the bounds, and
    /// a negative `d` of less than `LENGTH_EPS` lies just outside them.
    Inset { high: bool, d: f64 },
}

/// A species radius: the least or the greatest there may be, or a share
/// of the map's extent (kept in range).
#[derive(Clone, Copy, Debug)]
enum Radius {
    Zero,
    Least,
    Greatest,
    Share(f64),
}

#[derive(Clone, Debug)]
struct Species {
    speed: f64,
    radius: Radius,
    air: bool,
    traits: Vec<f64>,
}

/// A requirement, as a share of what the whole team has of the trait.
#[derive(Clone, Copy, Debug)]
enum Share {
    None,
    /// Exactly the team's total.
    All,
    Half,
    /// A sliver: the team's total times 1e-12.
    Sliver,
    /// Invalid: more than the team has (by 1e-6 relative).
    Over,
    /// The smallest positive number, 5e-324.
    Least,
}

#[derive(Clone, Debug)]
struct Task {
    requires: Vec<Share>,
    duration: f64,
    from: At,
    /// None: no `to`; Some(None): `to` equal to `from`.
    to: Option<Option<At>>,
}

#[derive(Clone, Debug)]
enum Order {
    None,
    Chain,
    Pairs(Vec<(usize, usize)>),
}

#[derive(Clone, Debug)]
pub struct Spec {
    /// None: an open map over [-extent, extent]^2; else the bounds' low
    /// corner is `(-extent, -extent)` or the origin.
    bounds: Option<bool>,
    extent: f64,
    obstacles: Vec<(Shape, u8)>,
    /// A wall across the middle (blocking its spaces), with the robots'
    /// starts left of it and the tasks right of it: every path goes
    /// through its gap, or around it when air flies over.
    crossing: Option<(Shape, u8)>,
    /// The ground regions (none: ground is unrestricted).
    regions: Vec<Shape>,
    traits: usize,
    species: Vec<Species>,
    robots: Vec<(usize, At)>,
    tasks: Vec<Task>,
    precedence: Order,
    mutex: Vec<(usize, usize)>,
    /// Where the place `p0` is, if there is one.
    place: Option<At>,
    flaw: Option<Flaw>,
    solver: Solver,
}

/// The problem's `solver` options: extreme ones, or none.
#[derive(Clone, Debug)]
struct Solver {
    planner: &'static str,
    alpha: Option<f64>,
    time_limit: Option<f64>,
    improve: Option<f64>,
    node_limit: Option<u64>,
    open_limit: Option<u64>,
}

fn solver() -> impl Strategy<Value = Solver> {
    let planner = prop_oneof![Just("visibility"), Just("lazy-prm"), Just("straight")];
    let alpha = prop_oneof![3 => Just(None), 1 => Just(Some(0.0)), 1 => Just(Some(5e-324))];
    let seconds = || {
        prop_oneof![
            6 => Just(None),
            1 => Just(Some(5e-324)),
            1 => Just(Some(1e-9)),
            1 => Just(Some(ranges::SECONDS)),
        ]
    };
    let count = || prop_oneof![6 => Just(None), 1 => Just(Some(1)), 1 => Just(Some(u64::MAX))];
    (planner, alpha, seconds(), seconds(), count(), count()).prop_map(
        |(planner, alpha, time_limit, improve, node_limit, open_limit)| Solver {
            planner,
            alpha,
            time_limit,
            improve,
            node_limit,
            open_limit,
        },
    )
}

/// Numbers at and near the edges of their ranges, and ordinary ones.
fn unit() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![
        Just(0.0),
        Just(1.0),
        Just(0.5),
        Just(0.25),
        Just(1e-9),
        Just(1.0 - 1e-9),
        0.0..1.0f64,
    ]
}

fn size() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![2 => Just(0.2), 2 => Just(0.05), 1 => Just(1e-6), 3 => 0.01..0.3f64]
}

fn shape() -> impl Strategy<Value = Shape> {
    let xy = (unit(), unit());
    prop_oneof![
        12 => (xy.clone(), size(), size()).prop_map(|((x, y), w, h)| Shape::Rect { x, y, w, h }),
        2 => (xy.clone(), size(), size(), prop_oneof![Just(1e-9), Just(1e-6), Just(1e-3)])
            .prop_map(|((x, y), dx, dy, thin)| Shape::Spike { x, y, dx, dy, thin }),
        2 => (xy.clone(), size()).prop_map(|((x, y), s)| Shape::Collinear { x, y, s }),
        2 => (0.1..0.5f64, 0.1..0.5f64, 0.05..0.3f64, prop_oneof![Just(1e-3), 0.01..0.1f64])
            .prop_map(|(x, y, s, t)| Shape::Enclosure { x, y, s, t }),
        4 => (
            0.2..0.8f64,
            prop_oneof![Just(1e-3), 0.01..0.1f64],
            prop_oneof![Just(0.0), 0.0..0.9f64],
            prop_oneof![Just(1e-9), Just(1e-6), Just(0.01), 0.01..0.2f64],
        )
            .prop_map(|(x, t, at, gap)| Shape::Wall { x, t, at, gap }),
    ]
}

/// What makes a problem invalid on purpose (at most one per problem, so
/// that most are valid).
#[derive(Clone, Debug)]
enum Flaw {
    /// An obstacle that is no simple polygon.
    Polygon(Shape),
    /// The first task requires more of the first trait than the team has.
    Over,
}

fn flaw() -> impl Strategy<Value = Option<Flaw>> {
    let xy = (unit(), unit());
    let polygon = prop_oneof![
        (xy.clone(), size()).prop_map(|((x, y), s)| Shape::ZeroArea { x, y, s }),
        (xy.clone(), size()).prop_map(|((x, y), s)| Shape::Repeated { x, y, s }),
        (xy, size()).prop_map(|((x, y), s)| Shape::Bowtie { x, y, s }),
    ];
    prop_oneof![
        8 => Just(None),
        1 => polygon.prop_map(|s| Some(Flaw::Polygon(s))),
        1 => Just(Some(Flaw::Over)),
    ]
}

fn at() -> impl Strategy<Value = At> {
    prop_oneof![
        6 => (unit(), unit()).prop_map(|(x, y)| At::Frac(x, y)),
        2 => (0..8usize, 0..8usize).prop_map(|(k, i)| At::Vertex(k, i)),
        2 => (0..8usize, 0..8usize).prop_map(|(k, i)| At::EdgeMid(k, i)),
        1 => Just(At::Inside),
        1 => Just(At::Place),
        1 => (any::<bool>(), prop_oneof![
            Just(ranges::RADIUS.0), Just(ranges::RADIUS.1), Just(-5e-10), Just(5e-10)
        ]).prop_map(|(high, d)| At::Inset { high, d }),
    ]
}

fn amount() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => Just(0.0),
        2 => Just(1.0),
        1 => Just(ranges::TRAIT),
        1 => Just(5e-324),
        1 => Just(1e-300),
        2 => 0.0..10.0f64,
    ]
}

fn species(traits: usize) -> impl Strategy<Value = Species> {
    let speed = prop_oneof![
        Just(ranges::SPEED.0),
        Just(ranges::SPEED.1),
        Just(1.0),
        ranges::SPEED.0..ranges::SPEED.1,
    ];
    let radius = prop_oneof![
        4 => Just(Radius::Zero),
        1 => Just(Radius::Least),
        1 => Just(Radius::Greatest),
        2 => prop_oneof![Just(1e-3), Just(0.01), 1e-4..0.05f64].prop_map(Radius::Share),
    ];
    (
        speed,
        radius,
        any::<bool>(),
        prop::collection::vec(amount(), traits),
    )
        .prop_map(|(speed, radius, air, traits)| Species {
            speed,
            radius,
            air,
            traits,
        })
}

fn share() -> impl Strategy<Value = Share> {
    prop_oneof![
        3 => Just(Share::None),
        2 => Just(Share::All),
        3 => Just(Share::Half),
        1 => Just(Share::Sliver),
        1 => Just(Share::Least),
    ]
}

fn task(traits: usize) -> impl Strategy<Value = Task> {
    let duration = prop_oneof![Just(0.0), Just(ranges::DURATION), Just(1e-9), 0.0..100.0f64];
    let to = prop_oneof![
        Just(None),
        Just(Some(None)),
        at().prop_map(|a| Some(Some(a)))
    ];
    (prop::collection::vec(share(), traits), duration, at(), to).prop_map(
        |(requires, duration, from, to)| Task {
            requires,
            duration,
            from,
            to,
        },
    )
}

/// Two different tasks (of up to 6, taken modulo the number there are):
/// precedence and mutex pairs. Cycles may come of them.
fn pair() -> impl Strategy<Value = (usize, usize)> {
    (0..6usize, 1..6usize).prop_map(|(a, d)| (a, a + d))
}

pub fn spec() -> impl Strategy<Value = Spec> {
    let extent = prop_oneof![
        Just(1e-3),
        Just(1.0),
        Just(100.0),
        Just(1e5),
        Just(ranges::COORDINATE),
    ];
    let bounds = prop_oneof![1 => Just(None), 3 => any::<bool>().prop_map(Some)];
    let obstacles = prop::collection::vec((shape(), 0..3u8), 0..4);
    let strip = |y: f64, h: f64| Shape::Rect {
        x: 0.0,
        y,
        w: 1.0,
        h,
    };
    let column = |x: f64, w: f64| Shape::Rect {
        x,
        y: 0.0,
        w,
        h: 1.0,
    };
    let regions = prop_oneof![
        4 => Just(Vec::new()),
        1 => Just(vec![strip(0.0, 1.0)]),
        // Two halves that meet along a seam.
        1 => Just(vec![strip(0.0, 0.5), strip(0.5, 0.5)]),
        1 => (0.0..0.7f64, 0.1..0.3f64, 0.0..0.7f64, 0.1..0.3f64)
            .prop_map(move |(y, h, x, w)| vec![strip(y, h), column(x, w)]),
        1 => shape().prop_map(|s| vec![s]),
    ];
    let crossing = prop_oneof![
        1 => Just(None),
        1 => (
            prop_oneof![Just(0.0), Just(0.5), 0.0..0.9f64],
            prop_oneof![Just(1e-6), Just(0.01), 0.01..0.2f64],
            0..3u8,
        )
            .prop_map(|(at, gap, b)| Some((Shape::Wall { x: 0.5, t: 0.02, at, gap }, b))),
    ];
    let map = (bounds, extent, obstacles, crossing, regions);
    (1..4usize, map, flaw(), solver()).prop_flat_map(
        |(traits, (bounds, extent, obstacles, crossing, regions), flaw, solver)| {
            let tasks = prop::collection::vec(task(traits), 0..6);
            let order = prop_oneof![
                Just(Order::None),
                Just(Order::Chain),
                prop::collection::vec(pair(), 0..4).prop_map(Order::Pairs),
            ];
            (
                prop::collection::vec(species(traits), 1..4),
                prop::collection::vec((0..3usize, at()), 1..5),
                tasks,
                order,
                prop::collection::vec(pair(), 0..3),
                prop::option::of(at()),
            )
                .prop_map(move |(species, robots, tasks, precedence, mutex, place)| {
                    Spec {
                        bounds,
                        extent,
                        obstacles: obstacles.clone(),
                        crossing: crossing.clone(),
                        regions: regions.clone(),
                        traits,
                        species,
                        robots,
                        tasks,
                        precedence,
                        mutex,
                        place,
                        flaw: flaw.clone(),
                        solver: solver.clone(),
                    }
                })
        },
    )
}

impl Spec {
    /// The bounds' corners (the extent box of an open map).
    fn corners(&self) -> ((f64, f64), (f64, f64)) {
        let e = self.extent;
        match self.bounds {
            Some(false) => ((0.0, 0.0), (e, e)),
            _ => ((-e, -e), (e, e)),
        }
    }

    /// A unit point on the map.
    fn scale(&self, (x, y): (f64, f64)) -> [f64; 2] {
        let ((x0, y0), (x1, y1)) = self.corners();
        [x0 + x * (x1 - x0), y0 + y * (y1 - y0)]
    }

    /// The obstacles, the crossing wall's first, a flawed one last.
    fn obstacles(&self) -> Vec<(Shape, u8)> {
        let flawed = match &self.flaw {
            Some(Flaw::Polygon(s)) => Some((s.clone(), 0)),
            _ => None,
        };
        self.crossing
            .iter()
            .chain(&self.obstacles)
            .cloned()
            .chain(flawed)
            .collect()
    }

    /// `at` moved to the left (the robots') or the right (the tasks') of
    /// the crossing wall, when there is one.
    fn side(&self, at: &At, left: bool) -> At {
        match (at, &self.crossing) {
            (At::Frac(x, y), Some(_)) if left => At::Frac(0.15 * x, *y),
            (At::Frac(x, y), Some(_)) => At::Frac(0.85 + 0.15 * x, *y),
            _ => at.clone(),
        }
    }

    fn polygons(&self) -> Vec<Vec<[f64; 2]>> {
        let open = self.bounds.is_none();
        self.obstacles()
            .iter()
            .filter(|_| !open)
            .flat_map(|(s, _)| s.polygons())
            .map(|p| p.into_iter().map(|q| self.scale(q)).collect())
            .collect()
    }

    fn point(&self, at: &At, polygons: &[Vec<[f64; 2]>]) -> Value {
        let vertex = |k: usize, i: usize| {
            let p = &polygons[k % polygons.len()];
            (p[i % p.len()], p[(i + 1) % p.len()])
        };
        let p = match *at {
            At::Vertex(k, i) if !polygons.is_empty() => vertex(k, i).0,
            At::EdgeMid(k, i) if !polygons.is_empty() => {
                let (a, b) = vertex(k, i);
                [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0]
            }
            At::Inside => match self.obstacles.iter().find_map(|(s, _)| match *s {
                Shape::Enclosure { x, y, s, t } => Some((x + t + s / 2.0, y + t + s / 2.0)),
                _ => None,
            }) {
                Some(c) => self.scale(c),
                None => self.scale((0.5, 0.5)),
            },
            At::Frac(x, y) => self.scale((x, y)),
            At::Place if self.place.is_some() => return json!("p0"),
            At::Inset { high, d } => {
                let ((x0, y0), (x1, y1)) = self.corners();
                match high {
                    false => [x0 + d, y0 + d],
                    true => [x1 - d, y1 - d],
                }
            }
            _ => self.scale((0.5, 0.5)),
        };
        json!(p)
    }

    fn map(&self, polygons: &[Vec<[f64; 2]>]) -> Value {
        let Some(_) = self.bounds else {
            return json!("open");
        };
        let ((x0, y0), (x1, y1)) = self.corners();
        let mut blocks = Vec::new();
        for (s, b) in &self.obstacles() {
            let spaces = [json!(["ground"]), json!(["air"]), json!(["ground", "air"])];
            blocks.extend(std::iter::repeat_n(
                spaces[*b as usize].clone(),
                s.polygons().len(),
            ));
        }
        let obstacles: Vec<Value> = polygons
            .iter()
            .zip(blocks)
            .enumerate()
            .map(|(i, (p, b))| json!({"name": format!("o{i}"), "polygon": p, "blocks": b}))
            .collect();
        let regions: Vec<Value> = self
            .regions
            .iter()
            .flat_map(|s| s.polygons())
            .map(|p| {
                let p: Vec<[f64; 2]> = p.into_iter().map(|q| self.scale(q)).collect();
                json!({"polygon": p, "spaces": ["ground"]})
            })
            .collect();
        json!({
            "bounds": {"min": [x0, y0], "max": [x1, y1]},
            "obstacles": obstacles,
            "regions": regions,
        })
    }

    fn pairs(&self) -> Vec<Value> {
        let n = self.tasks.len();
        let name = |i: usize| format!("t{}", i % n.max(1));
        match &self.precedence {
            _ if n == 0 => Vec::new(),
            Order::None => Vec::new(),
            Order::Chain => (1..n).map(|i| json!([name(i - 1), name(i)])).collect(),
            Order::Pairs(p) => p
                .iter()
                .filter(|&&(a, b)| a % n != b % n)
                .map(|&(a, b)| json!([name(a), name(b)]))
                .collect(),
        }
    }

    /// The problem file.
    pub fn json(&self) -> Value {
        let polygons = self.polygons();
        let traits: Vec<String> = (0..self.traits).map(|i| format!("q{i}")).collect();
        let row = |v: &[f64]| -> Value {
            traits
                .iter()
                .zip(v)
                .filter(|(_, a)| **a != 0.0)
                .map(|(t, a)| (t.clone(), json!(a)))
                .collect::<serde_json::Map<_, _>>()
                .into()
        };
        let radius = |r: Radius| match r {
            Radius::Zero => 0.0,
            Radius::Least => ranges::RADIUS.0,
            Radius::Greatest => ranges::RADIUS.1,
            Radius::Share(f) => (f * self.extent).clamp(ranges::RADIUS.0, ranges::RADIUS.1),
        };
        let species: Vec<Value> = self
            .species
            .iter()
            .enumerate()
            .map(|(i, s)| {
                json!({
                    "name": format!("s{i}"), "traits": row(&s.traits), "speed": s.speed,
                    "radius": radius(s.radius), "space": if s.air { "air" } else { "ground" },
                })
            })
            .collect();
        let robots: Vec<Value> = self
            .robots
            .iter()
            .enumerate()
            .map(|(i, (s, at))| {
                json!({
                    "name": format!("r{i}"), "species": format!("s{}", s % self.species.len()),
                    "at": self.point(&self.side(at, true), &polygons),
                })
            })
            .collect();
        let team: Vec<f64> = (0..self.traits)
            .map(|u| {
                self.robots
                    .iter()
                    .map(|(s, _)| self.species[s % self.species.len()].traits[u])
                    .sum()
            })
            .collect();
        let over = matches!(self.flaw, Some(Flaw::Over));
        let tasks: Vec<Value> = self.tasks.iter().enumerate().map(|(i, t)| {
            let share = |u: usize| if over && i == 0 && u == 0 { Share::Over } else { t.requires[u] };
            let requires: Vec<f64> = (0..self.traits).map(share).zip(&team).map(|(s, &all)| match s {
                Share::None => 0.0,
                Share::All => all,
                Share::Half => all / 2.0,
                Share::Sliver => all * 1e-12,
                Share::Over => (all * (1.0 + 1e-6)).max(1.0),
                Share::Least => 5e-324,
            }).collect();
            let mut v = json!({
                "name": format!("t{i}"), "requires": row(&requires),
                "duration": t.duration, "from": self.point(&self.side(&t.from, false), &polygons),
            });
            match &t.to {
                None => {}
                Some(None) => v["to"] = v["from"].clone(),
                Some(Some(to)) => v["to"] = self.point(&self.side(to, false), &polygons),
            }
            v
        }).collect();
        let n = self.tasks.len().max(1);
        let mutex: Vec<Value> = self
            .mutex
            .iter()
            .filter(|_| !self.tasks.is_empty())
            .filter(|&&(a, b)| a % n != b % n)
            .map(|&(a, b)| json!([format!("t{}", a % n), format!("t{}", b % n)]))
            .collect();
        json!({
            "format": "itags-problem/1", "name": "extreme", "traits": traits,
            "map": self.map(&polygons), "species": species, "robots": robots,
            "tasks": tasks, "precedence": self.pairs(), "mutex": mutex,
            "places": self.places(&polygons), "solver": self.solver(),
        })
    }

    fn places(&self, polygons: &[Vec<[f64; 2]>]) -> Value {
        match &self.place {
            // The place itself is never given by name.
            Some(at) if !matches!(at, At::Place) => json!({"p0": self.point(at, polygons)}),
            Some(_) => json!({"p0": self.scale((0.5, 0.5))}),
            None => json!({}),
        }
    }

    fn solver(&self) -> Value {
        let s = &self.solver;
        let mut v = json!({"planner": s.planner, "seed": 7});
        let keys = [
            ("alpha", s.alpha.map(Value::from)),
            ("time_limit", s.time_limit.map(Value::from)),
            ("improve", s.improve.map(Value::from)),
            ("node_limit", s.node_limit.map(Value::from)),
            ("open_limit", s.open_limit.map(Value::from)),
        ];
        for (key, value) in keys {
            if let Some(x) = value {
                v[key] = x;
            }
        }
        v
    }
}

impl Spec {
    /// Where an error must point when the spec is flawed on purpose (None:
    /// no flaw, or one the problem does not show: an obstacle of an open
    /// map, a requirement of no task).
    pub fn flaw_path(&self) -> Option<String> {
        match self.flaw.as_ref()? {
            Flaw::Polygon(_) if self.bounds.is_some() => {
                Some(format!("map.obstacles[{}]", self.polygons().len() - 1))
            }
            Flaw::Over if !self.tasks.is_empty() => Some("tasks[0].requires.q0".to_string()),
            _ => None,
        }
    }
}
