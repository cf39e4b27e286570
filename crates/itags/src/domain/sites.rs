//! Where a generated problem's sites are ([`Layout`]).
//!
//! On a generated map every site is a sampled free point, written to the
//! file's `places`. On a RoboCup map the scenario's entries stand in where
//! they fit (refuges for hospitals, civilians for survivors, fires for fires,
//! agents for robot starts) and are referred to by the names the map file's
//! loader gives them (`refuge-0`, `civilian-3`, ...); only the sites the
//! scenario lacks are sampled (on roads, or on roofs for the air).

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

use super::map_kind::{MapKind, RobocupMapFile};
use super::maps::{
    BlocksMap, CityMap, blocks, city, free_points, map_bounds, round, sample_points, within,
};
use crate::geometry::{Point, Rect, ring_boundary_distance, ring_contains};
use crate::problem::file::{MapObject, MapSpec};
use crate::world::robocup::RobocupMap;
use crate::world::{MapFileFormat, SpaceId};

/// What a scenario unit's site is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum SiteKind {
    /// A survivor on the ground: a scenario civilian where there is one.
    Survivor,
    /// A fire on the ground: a scenario fire where there is one.
    Fire,
    /// Anywhere on the ground.
    Ground,
    /// On a roof that blocks the ground but not the air: only the air can
    /// reach it.
    Roof,
}

/// The sites of a problem: its map, the places written to the file, and
/// the place names the tasks and robots refer to.
pub(super) struct Layout {
    pub map: MapSpec,
    /// Places to write to the file, in order.
    pub places: Vec<(String, Point)>,
    /// Where deliveries start (and, on generated maps, every robot).
    pub depot: String,
    pub hospitals: Vec<String>,
    /// Robot r starts at `starts[r % starts.len()]`.
    pub starts: Vec<String>,
    /// The site of each unit, in order.
    pub sites: Vec<String>,
}

/// Seed of the ground site stream (kept from the first generator, so its
/// problems did not change when the code was shared).
const GROUND_SALT: u64 = 0x51735;
/// Seed of the roof site stream.
const ROOF_SALT: u64 = 0x2007_f5ee;
/// Clearance of a roof site from the roof's edge.
const ROOF_CLEARANCE: f64 = 1.0;
/// Road sites keep `radius + ROAD_MARGIN` from their road's outline.
const ROAD_MARGIN: f64 = 0.25;

/// Lays out the sites: a depot named `depot`, `hospitals` hospitals
/// (`hospital-h`; a RoboCup scenario's refuges instead), robot starts and
/// one site per unit, named as given where it is sampled. Ground sites have
/// room for a robot of `radius`.
pub(super) fn layout(
    kind: &MapKind,
    seed: u64,
    depot: &str,
    hospitals: usize,
    units: &[(SiteKind, String)],
    radius: f64,
) -> Layout {
    match kind {
        MapKind::Blocks => {
            let map = blocks(&BlocksMap::default(), seed);
            generated_layout(map, seed, depot, hospitals, units, radius)
        }
        MapKind::City => {
            let map = city(&CityMap::default(), seed);
            generated_layout(map, seed, depot, hospitals, units, radius)
        }
        MapKind::Robocup(file) => robocup_layout(file, seed, depot, hospitals, units, radius),
    }
}

/// [`layout`] on a generated `map` (made from `seed`): every site sampled.
fn generated_layout(
    map: MapObject,
    seed: u64,
    depot: &str,
    hospitals: usize,
    units: &[(SiteKind, String)],
    radius: f64,
) -> Layout {
    let roofs = roof_count(units);
    let ground = free_points(
        &map,
        "ground",
        radius,
        1 + hospitals + units.len() - roofs,
        seed ^ GROUND_SALT,
    );
    let roof_polygons: Vec<&[Point]> = map
        .obstacles
        .iter()
        .filter(|o| !o.blocks.iter().any(|s| s == "air"))
        .map(|o| &o.polygon[..])
        .collect();
    let roof = roof_points(&roof_polygons, roofs, seed ^ ROOF_SALT);
    let b = map_bounds(&map).expect("generated maps have bounds");
    let centre = Point::new((b.min.x + b.max.x) / 2.0, (b.min.y + b.max.y) / 2.0);
    let mut sampler = Sampled::new(ground, roof, centre);
    let depot = sampler.ground(depot);
    let hospitals = hospital_names(hospitals)
        .map(|h| sampler.ground(&h))
        .collect();
    let scenario = Scenario::default();
    finish(
        MapSpec::Object(map),
        sampler,
        depot,
        hospitals,
        &scenario,
        units,
    )
}

/// [`layout`] on a RoboCup map: the scenario's places where they fit, the
/// rest sampled.
fn robocup_layout(
    file: &RobocupMapFile,
    seed: u64,
    depot: &str,
    hospitals: usize,
    units: &[(SiteKind, String)],
    radius: f64,
) -> Layout {
    let roofs = roof_count(units);
    let scenario = Scenario::of(file.map(), radius);
    // Sample just what the scenario lacks.
    let lacking = units
        .iter()
        .filter(|(k, _)| match k {
            SiteKind::Survivor => scenario.civilians.is_empty(),
            SiteKind::Fire => scenario.fires.is_empty(),
            SiteKind::Ground => true,
            SiteKind::Roof => false,
        })
        .count();
    let ground = road_points(
        file.map(),
        radius,
        usize::from(scenario.depot().is_none())
            + if scenario.refuges.is_empty() {
                hospitals
            } else {
                0
            }
            + lacking,
        seed ^ GROUND_SALT,
    );
    let roof_polygons: Vec<&[Point]> = file
        .map()
        .buildings
        .iter()
        .map(|b| &b.polygon[..])
        .collect();
    let roof = roof_points(&roof_polygons, roofs, seed ^ ROOF_SALT);
    // A scenario place is on a road; else the middle of the map.
    let b = file.map().bounds;
    let fallback = file.map().places.first().map_or(
        Point::new((b.min.x + b.max.x) / 2.0, (b.min.y + b.max.y) / 2.0),
        |(_, p)| *p,
    );
    let mut sampler = Sampled::new(ground, roof, fallback);
    let depot = match scenario.depot() {
        Some(d) => d.to_string(),
        None => sampler.ground(depot),
    };
    let hospitals = if scenario.refuges.is_empty() {
        hospital_names(hospitals)
            .map(|h| sampler.ground(&h))
            .collect()
    } else {
        scenario.refuges.clone()
    };
    let map = MapSpec::Object(MapObject {
        file: Some(file.path().to_string_lossy().into_owned()),
        format: Some(MapFileFormat::RobocupGml.name().to_string()),
        scale: (file.scale() != 1.0).then_some(file.scale()),
        ..MapObject::default()
    });
    finish(map, sampler, depot, hospitals, &scenario, units)
}

/// How many units are on roofs.
fn roof_count(units: &[(SiteKind, String)]) -> usize {
    units.iter().filter(|u| u.0 == SiteKind::Roof).count()
}

/// The names of `n` sampled hospitals: `hospital-0`, `hospital-1`, ...
fn hospital_names(n: usize) -> impl Iterator<Item = String> {
    (0..n).map(|h| format!("hospital-{h}"))
}

/// The layout of the sites chosen so far: each unit's site (a scenario
/// place where one fits, else sampled) and the robot starts.
fn finish(
    map: MapSpec,
    mut sampler: Sampled,
    depot: String,
    hospitals: Vec<String>,
    scenario: &Scenario,
    units: &[(SiteKind, String)],
) -> Layout {
    let (mut survivors, mut fires) = (0, 0);
    let cycle = |list: &[String], k: &mut usize| {
        let name = list[*k % list.len()].clone();
        *k += 1;
        name
    };
    let sites = units
        .iter()
        .map(|(kind, name)| match kind {
            SiteKind::Survivor if !scenario.civilians.is_empty() => {
                cycle(&scenario.civilians, &mut survivors)
            }
            SiteKind::Fire if !scenario.fires.is_empty() => cycle(&scenario.fires, &mut fires),
            SiteKind::Roof => sampler.roof(name),
            _ => sampler.ground(name),
        })
        .collect();
    let starts = if scenario.agents.is_empty() {
        vec![depot.clone()]
    } else {
        scenario.agents.clone()
    };
    Layout {
        map,
        places: sampler.places,
        depot,
        hospitals,
        starts,
        sites,
    }
}

/// Sampled points handed out in order, each becoming a place.
struct Sampled {
    ground: Vec<Point>,
    roof: Vec<Point>,
    next_ground: usize,
    next_roof: usize,
    places: Vec<(String, Point)>,
}

impl Sampled {
    /// `fallback` stands in for ground points when there are none.
    fn new(mut ground: Vec<Point>, roof: Vec<Point>, fallback: Point) -> Sampled {
        if ground.is_empty() {
            ground.push(fallback);
        }
        Sampled {
            ground,
            roof,
            next_ground: 0,
            next_roof: 0,
            places: Vec::new(),
        }
    }

    /// The next ground point (again from the first when a crowded map gave
    /// fewer than asked).
    fn ground(&mut self, name: &str) -> String {
        let p = self.ground[self.next_ground % self.ground.len()];
        self.next_ground += 1;
        self.places.push((name.to_string(), p));
        name.to_string()
    }

    /// The next roof point; a ground point when the map has no roof.
    fn roof(&mut self, name: &str) -> String {
        if self.roof.is_empty() {
            return self.ground(name);
        }
        let p = self.roof[self.next_roof % self.roof.len()];
        self.next_roof += 1;
        self.places.push((name.to_string(), p));
        name.to_string()
    }
}

/// A RoboCup scenario's places by role, in scenario order.
#[derive(Default)]
struct Scenario {
    refuges: Vec<String>,
    civilians: Vec<String>,
    fires: Vec<String>,
    /// Fire brigades, ambulance teams and police forces.
    agents: Vec<String>,
    /// Fire stations, ambulance centres and police offices.
    centres: Vec<String>,
}

impl Scenario {
    /// The scenario's places where a ground robot of `radius` can stand
    /// (as validation judges it); the others are left out, so that sites
    /// are sampled in their stead.
    fn of(map: &RobocupMap, radius: f64) -> Scenario {
        let mut s = Scenario::default();
        let ground = SpaceId::from(0);
        let geometry = map.geometry(ground);
        let boxes = geometry.boxes();
        let stands = |p: Point| geometry.stand_among(&boxes, ground, p, radius).is_ok();
        for (name, _) in map.places.iter().filter(|(_, p)| stands(*p)) {
            let kind = name.rsplit_once('-').map_or(name.as_str(), |(k, _)| k);
            let list = match kind {
                "refuge" => &mut s.refuges,
                "civilian" => &mut s.civilians,
                "fire" => &mut s.fires,
                "firebrigade" | "ambulanceteam" | "policeforce" => &mut s.agents,
                "firestation" | "ambulancecentre" | "policeoffice" => &mut s.centres,
                _ => continue,
            };
            list.push(name.clone());
        }
        s
    }

    /// The first centre, else the first agent's position.
    fn depot(&self) -> Option<&str> {
        self.centres
            .first()
            .or(self.agents.first())
            .map(String::as_str)
    }
}

/// `n` points on the map's roads (rounded to 1/100), each at least
/// `radius + ROAD_MARGIN` inside its road and in no building; rejection
/// sampling over the bounds, deterministic in `seed`. Where roads are too
/// narrow to find them in `1000 n + 1000` draws, the rest keep half that
/// distance, then any (such sites may be too tight for the robots; the
/// motion layer then says so).
fn road_points(map: &RobocupMap, radius: f64, n: usize, seed: u64) -> Vec<Point> {
    let full = radius.max(0.0) + ROAD_MARGIN;
    let mut out = Vec::with_capacity(n);
    for clearance in [full, full / 2.0, 0.0] {
        if out.len() < n {
            out.extend(road_points_with(map, clearance, n - out.len(), seed));
        }
    }
    out
}

fn road_points_with(map: &RobocupMap, clearance: f64, n: usize, seed: u64) -> Vec<Point> {
    let boxed = |ring: &[Point]| Rect::around(ring.iter().copied());
    let roads: Vec<(&[Point], Rect)> = map
        .roads
        .iter()
        .filter_map(|r| Some((&r.polygon[..], boxed(&r.polygon)?)))
        .collect();
    let buildings: Vec<(&[Point], Rect)> = map
        .buildings
        .iter()
        .filter_map(|b| Some((&b.polygon[..], boxed(&b.polygon)?)))
        .collect();
    let b = map.bounds;
    if roads.is_empty() {
        return Vec::new();
    }
    sample_points(b.min, b.max, n, seed, |p| {
        let on_road = roads.iter().any(|(ring, r)| {
            within(r, p) && ring_contains(ring, p) && ring_boundary_distance(ring, p) >= clearance
        });
        on_road
            && b.contains_disc(p, clearance)
            && !buildings
                .iter()
                .any(|(ring, r)| within(r, p) && ring_contains(ring, p))
    })
}

/// `n` points (rounded to 1/100) on the given roofs, at least
/// [`ROOF_CLEARANCE`] inside; each on another roof while there are roofs
/// left (taken in random order, then again). Deterministic in `seed`.
fn roof_points(roofs: &[&[Point]], n: usize, seed: u64) -> Vec<Point> {
    let mut out = Vec::with_capacity(n);
    if roofs.is_empty() || n == 0 {
        return out;
    }
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let mut order: Vec<usize> = Vec::new();
    let mut misses = 0;
    while out.len() < n && misses < 10 * roofs.len() + 10 {
        if order.is_empty() {
            order = (0..roofs.len()).collect();
            rand::seq::SliceRandom::shuffle(order.as_mut_slice(), &mut rng);
        }
        let ring = roofs[order.pop().expect("refilled above")];
        let Some(r) = Rect::around(ring.iter().copied()) else {
            continue;
        };
        let found = (0..200).find_map(|_| {
            let p = Point::new(
                round(rng.gen_range(r.min.x..=r.max.x)),
                round(rng.gen_range(r.min.y..=r.max.y)),
            );
            (ring_contains(ring, p) && ring_boundary_distance(ring, p) >= ROOF_CLEARANCE)
                .then_some(p)
        });
        match found {
            Some(p) => out.push(p),
            None => misses += 1,
        }
    }
    out
}
