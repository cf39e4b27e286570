//! The `itags-problem/1` document as written in a file, before validation.
//!
//! These types mirror FORMAT.md key for key; they accept anything of the
//! right JSON shape and leave the meaning to validation ([`super::Problem::from_file`]).

use std::fmt;

use serde::de::{self, MapAccess, SeqAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::geometry::Point;

/// The format tag this build reads and writes.
pub const PROBLEM_FORMAT: &str = "itags-problem/1";

/// A whole problem document, the top-level object of an `itags-problem/1`
/// file: what [`super::Problem::parse`] deserialises before validating, and
/// what [`super::Problem::to_file`] writes back.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ProblemFile {
    /// `format`: the version tag; must be [`PROBLEM_FORMAT`].
    pub format: String,
    /// `name`: names the problem (non-empty); solutions repeat it as their
    /// `problem` key.
    pub name: String,
    /// `description`: optional free text for people (where the problem comes
    /// from, what it tests); the solver ignores it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// `traits`: the trait columns of the matrices Q and Y*, in this order.
    /// Every trait a species or task names must be listed; default empty.
    #[serde(default)]
    pub traits: Vec<String>,
    /// `map`: where the robots move.
    pub map: MapSpec,
    /// `places`: named points, usable wherever a point is expected (`at`,
    /// `from`, `to`); default none.
    #[serde(default, skip_serializing_if = "Entries::is_empty")]
    pub places: Entries<Point>,
    /// `species`: the kinds of robot, each with its traits, speed, radius and
    /// space.
    pub species: Vec<SpeciesSpec>,
    /// `robots`: the team, each robot one of the species.
    pub robots: Vec<RobotSpec>,
    /// `tasks`: what must be done, with the traits each task's coalition must
    /// reach.
    pub tasks: Vec<TaskSpec>,
    /// `precedence`: pairs of task names `[a, b]`, meaning a must end before
    /// b starts; must be acyclic. Default none.
    #[serde(default)]
    pub precedence: Vec<(String, String)>,
    /// `mutex`: pairs of task names `[a, b]` that must not overlap in time,
    /// in either order. Default none.
    #[serde(default)]
    pub mutex: Vec<(String, String)>,
    /// `solver`: optional default solver options for this problem.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solver: Option<SolverSpec>,
}

/// `"open"` or an object; which object keys make sense together is checked
/// by validation.
// One per problem, so the size of the object variant costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum MapSpec {
    /// `"map": "open"`: no bounds and no obstacles; every straight line is a
    /// path.
    Open,
    /// A map object: inline bounds, obstacles and regions, or a map file.
    Object(MapObject),
}

/// `map` as an object: an inline map (`bounds`, with optional `obstacles`
/// and `regions`), a map file (`file` and `format`, optional `scale`) or a
/// ROS map (`ros`, optional `blocks`, `unknown` and `convention`): one of
/// the three.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MapObject {
    /// `map.bounds`: the rectangle every free point lies in; required for an
    /// inline map.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bounds: Option<BoundsSpec>,
    /// `map.obstacles`: polygons that block some spaces; default none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<ObstacleSpec>,
    /// `map.regions`: polygons that confine some spaces (a space with
    /// regions is free only inside one of them); default none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub regions: Vec<RegionSpec>,
    /// `map.file`: path of a map file, relative to the problem file's
    /// folder; needs `format`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// `map.format`: how to read `file`; only `"robocup-gml"` (a RoboCup
    /// Rescue GML map) is known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub format: Option<String>,
    /// Multiplies every coordinate of a map file (RoboCup maps are often in
    /// millimetres: 0.001). Default 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<f64>,
    /// `map.ros`: path of a ROS `map_server` YAML file (with its PGM or PNG
    /// image), relative to the problem file's folder; alone or with
    /// `blocks` and `unknown`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ros: Option<String>,
    /// `map.blocks`: the spaces a ROS map's blocked cells block; default
    /// every space.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub blocks: Option<Vec<String>>,
    /// `map.unknown`: `"blocked"` (the default) or `"free"`: what a ROS
    /// map's unknown cells are.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unknown: Option<String>,
    /// `map.convention`: `"map_server"` (the default) or `"grstapse"`: how a
    /// ROS map's YAML file and image are read (grstapse reads the image's
    /// rows from the bottom of the map and a sample below 127 as occupied).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub convention: Option<String>,
}

/// `map.bounds`: an axis-aligned rectangle, in map units (metres).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BoundsSpec {
    /// `min`: the corner with the smallest x and y, `[x, y]`.
    pub min: Point,
    /// `max`: the corner with the largest x and y; must exceed `min` in both
    /// coordinates.
    pub max: Point,
}

/// `map.obstacles[]`: a polygon that no robot of the spaces it blocks may
/// enter (nor come within its radius of).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObstacleSpec {
    /// `name`: optional, unique among obstacles; used in messages (e.g.
    /// `inside obstacle "block-1"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// `polygon`: a simple ring of at least 3 `[x, y]` points, either
    /// orientation, first point not repeated at the end.
    pub polygon: Vec<Point>,
    /// `blocks`: the spaces (e.g. `"ground"`) this obstacle blocks; at least
    /// one.
    pub blocks: Vec<String>,
}

/// `map.regions[]`: a polygon where robots of its spaces may be. A space
/// with at least one region is free only inside its regions (roads for
/// `ground` on a RoboCup map, say).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RegionSpec {
    /// `name`: optional, unique among regions; used in messages.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// `polygon`: a simple ring of at least 3 `[x, y]` points, as for
    /// obstacles.
    pub polygon: Vec<Point>,
    /// `spaces`: the spaces this region belongs to; at least one.
    pub spaces: Vec<String>,
}

/// `species[]`: a kind of robot. Robots of one species share its traits
/// (a row of Q), its speed, its size and the space it moves in.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpeciesSpec {
    /// `species[].name`: what robots name in their `species` key; unique.
    pub name: String,
    /// `species[].traits`: trait name to value (>= 0) each robot of this
    /// species brings to a coalition; a trait left out counts as 0.
    #[serde(default)]
    pub traits: Entries<f64>,
    /// `species[].speed`: travel speed in map units per second; > 0.
    pub speed: f64,
    /// `species[].radius`: in map units (>= 0, default 0); every point within
    /// it of the robot's path must be free.
    #[serde(default)]
    pub radius: f64,
    /// `species[].space`: the space it moves in (`"ground"`, `"air"`, any
    /// name), which decides which obstacles and regions apply to it.
    pub space: String,
}

/// `robots[]`: one member of the team.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotSpec {
    /// `robots[].name`: unique; solutions name the robot by it in coalitions
    /// and legs.
    pub name: String,
    /// `robots[].species`: the name of one of the `species`.
    pub species: String,
    /// `robots[].at`: where the robot starts, a point or a place name; must
    /// be free for its species.
    pub at: PointSpec,
}

/// `tasks[]`: one task, done by a coalition of robots that together reach
/// its trait requirements.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskSpec {
    /// `tasks[].name`: unique; `precedence`, `mutex` and solutions refer to
    /// the task by it.
    pub name: String,
    /// `tasks[].requires`: trait name to the total (>= 0) the coalition's
    /// members must reach together (a row of Y*). Default empty: a
    /// milestone, which needs no robot.
    #[serde(default)]
    pub requires: Entries<f64>,
    /// `tasks[].duration`: the static duration in seconds (>= 0), added to
    /// the time the coalition takes to move from `from` to `to`.
    pub duration: f64,
    /// `tasks[].from`: the initial configuration, where every member must
    /// be when the task starts; a point or a place name.
    pub from: PointSpec,
    /// `tasks[].to`: the terminal configuration, where every member is when
    /// the task ends; defaults to `from`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to: Option<PointSpec>,
}

/// Default solver options a problem may carry; command-line flags override.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SolverSpec {
    /// `solver.alpha`: the weight of NSQ in TETAQ = (1 - alpha) APR +
    /// alpha NSQ, in [0, 1]; 0 searches on APR alone, 1 on NSQ alone.
    /// Default 0.5.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    /// `solver.algorithm`: one of [`super::Algorithm`] (`itags`,
    /// `sequential` for ITAGS_S, or a baseline); default `itags`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub algorithm: Option<String>,
    /// `solver.planner`: the motion planner, one of [`super::PlannerKind`];
    /// default `visibility`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planner: Option<String>,
    /// `solver.time_limit`: wall-time limit in seconds (> 0); default none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_limit: Option<f64>,
    /// `solver.node_limit`: limit on expanded search nodes (>= 1); default
    /// none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node_limit: Option<u64>,
    /// `solver.open_limit`: limit on search nodes waiting in the open list
    /// (>= 1); default none (the memory limit bounds them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub open_limit: Option<u64>,
    /// `solver.improve`: after the first solution, keep improving it for
    /// this many seconds (> 0), within the time limit; default none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub improve: Option<f64>,
    /// `solver.seed`: seeds every random choice (the sampling planner), so
    /// that a run can be repeated; default 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
}

/// Where a point is expected: coordinates or the name of a place.
#[derive(Clone, Debug, PartialEq)]
pub enum PointSpec {
    /// Coordinates `[x, y]`, in map units.
    At(Point),
    /// The name of one of the `places` (or of a place the map file defines).
    Place(String),
}

/// A JSON object read as an ordered list of members, so that repeated keys
/// are seen (and reported) instead of silently overwritten.
#[derive(Clone, Debug, PartialEq)]
pub struct Entries<T>(pub Vec<(String, T)>);

impl<T> Default for Entries<T> {
    fn default() -> Self {
        Entries(Vec::new())
    }
}

impl<T> Entries<T> {
    /// Whether the object has no members (e.g. a task that requires
    /// nothing); also decides whether `places` is written at all.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl Serialize for MapSpec {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            MapSpec::Open => s.serialize_str("open"),
            MapSpec::Object(o) => o.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for MapSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = MapSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(
                    r#""open" or an object with "bounds" (or "file" and "format", or "ros")"#,
                )
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<MapSpec, E> {
                if v == "open" {
                    Ok(MapSpec::Open)
                } else {
                    Err(E::invalid_value(de::Unexpected::Str(v), &self))
                }
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<MapSpec, A::Error> {
                MapObject::deserialize(de::value::MapAccessDeserializer::new(map))
                    .map(MapSpec::Object)
            }
        }
        d.deserialize_any(V)
    }
}

impl Serialize for PointSpec {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            PointSpec::At(p) => p.serialize(s),
            PointSpec::Place(name) => s.serialize_str(name),
        }
    }
}

impl<'de> Deserialize<'de> for PointSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = PointSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a point [x, y] or the name of a place")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<PointSpec, E> {
                Ok(PointSpec::Place(v.to_string()))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<PointSpec, A::Error> {
                let xy = <[f64; 2]>::deserialize(de::value::SeqAccessDeserializer::new(seq))?;
                Ok(PointSpec::At(xy.into()))
            }
        }
        d.deserialize_any(V)
    }
}

impl<T: Serialize> Serialize for Entries<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Entries<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = Entries<T>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an object")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Entries<T>, A::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = map.next_entry::<String, T>()? {
                    out.push((k, v));
                }
                Ok(Entries(out))
            }
        }
        d.deserialize_map(V(std::marker::PhantomData))
    }
}
