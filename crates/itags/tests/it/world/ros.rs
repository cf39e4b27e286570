//! ROS `map_server` maps: reading YAML, PGM and PNG as map_server does,
//! the obstacle polygons made from the cells, validation messages, round
//! trips, and paths against 8-connected grid paths.

use crate::common;

use std::path::{Path, PathBuf};

use common::grid;
use itags::domain::indoor::{IndoorMap, indoor, pgm_bytes, write_ros_map, yaml_text};
use itags::geometry::{Point, check_ring, polyline_length, ring_contains, signed_area};
use itags::motion::{Motion, PlannerKind};
use itags::problem::{Problem, SpeciesId};
use itags::world::Map;
use itags::world::ros::{
    self, CellState, MapMode, MapYaml, OccupancyGrid, UnknownCells, decode_image, grid as to_grid,
    read_yaml,
};
use rand::{Rng, SeedableRng};

/// A fresh folder for one test's files.
fn folder(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("itags-ros-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn meta(mode: MapMode, negate: bool) -> MapYaml {
    MapYaml {
        image: "map.pgm".into(),
        resolution: 0.5,
        origin: [1.0, 2.0, 0.0],
        negate,
        occupied_thresh: 0.65,
        free_thresh: 0.196,
        mode,
    }
}

/// The occupancy of one grey pixel of an 8-bit image.
fn grey(mode: MapMode, negate: bool, v: u16) -> i8 {
    ros::occupancy(&meta(mode, negate), &[v], 255, false)
}

#[test]
fn trinary_thresholds_and_negate() {
    use MapMode::Trinary;
    // p = (255 - v) / 255: 0 -> 1 (occupied), 254 -> 0.004 (free), 205 ->
    // 0.196078.. (just above free_thresh 0.196, so unknown), 90 -> 0.647
    // (below occupied_thresh 0.65: unknown), 89 -> 0.651 (occupied).
    assert_eq!(grey(Trinary, false, 0), 100);
    assert_eq!(grey(Trinary, false, 254), 0);
    assert_eq!(grey(Trinary, false, 205), -1);
    assert_eq!(grey(Trinary, false, 90), -1);
    assert_eq!(grey(Trinary, false, 89), 100);
    // 206: p = 0.19216 < 0.196: free.
    assert_eq!(grey(Trinary, false, 206), 0);
    // negate: p = v / 255.
    assert_eq!(grey(Trinary, true, 0), 0);
    assert_eq!(grey(Trinary, true, 255), 100);
    assert_eq!(grey(Trinary, true, 100), -1);
}

#[test]
fn scale_and_raw_modes() {
    use MapMode::{Raw, Scale};
    // Scale: between the thresholds, (p - 0.196) / (0.65 - 0.196) * 100
    // rounded: v = 128 gives p = 0.498, grade 66.5.. -> 67.
    assert_eq!(grey(Scale, false, 128), 67);
    assert_eq!(grey(Scale, false, 0), 100);
    assert_eq!(grey(Scale, false, 250), 0);
    // A pixel that is not opaque is unknown in scale mode, whatever it is.
    let m = meta(Scale, false);
    assert_eq!(ros::occupancy(&m, &[0, 254], 255, true), -1);
    assert_eq!(ros::occupancy(&m, &[0, 255], 255, true), 100);
    // Raw: the value itself, 0 to 100; above it unknown; negate ignored.
    assert_eq!(grey(Raw, false, 0), 0);
    assert_eq!(grey(Raw, false, 100), 100);
    assert_eq!(grey(Raw, true, 42), 42);
    assert_eq!(grey(Raw, false, 101), -1);
    assert_eq!(grey(Raw, false, 255), -1);
    // A 16-bit sample is scaled to 8 bits first: 65535 * 50 / 255.
    let raw = meta(Raw, false);
    assert_eq!(ros::occupancy(&raw, &[12850], 65535, false), 50);
}

#[test]
fn colour_is_averaged_and_trinary_averages_alpha_in() {
    let m = meta(MapMode::Trinary, false);
    // (0 + 0 + 255) / 3 = 85: p = 0.667 > 0.65: occupied.
    assert_eq!(ros::occupancy(&m, &[0, 0, 255], 255, false), 100);
    // (0 + 255 + 255) / 3 = 170: p = 0.333: unknown.
    assert_eq!(ros::occupancy(&m, &[0, 255, 255], 255, false), -1);
    // RGBA in trinary: (255 + 255 + 255 + 0) / 4 = 191.25, p = 0.25: unknown.
    assert_eq!(ros::occupancy(&m, &[255, 255, 255, 0], 255, true), -1);
    // Grey and alpha: grey counts for red, green and blue: (3 * 255 + 0) / 4.
    assert_eq!(ros::occupancy(&m, &[255, 0], 255, true), -1);
    assert_eq!(ros::occupancy(&m, &[255, 255], 255, true), 0);
}

#[test]
fn the_first_image_row_is_the_top_of_the_map() {
    // 3 x 2 image: only the top-left pixel is black.
    let image = decode_image(b"P2 3 2 255 0 254 254 254 254 254", "t.pgm").unwrap();
    let g = to_grid(&meta(MapMode::Trinary, false), &image);
    assert_eq!(g.data, vec![0, 0, 0, 100, 0, 0], "row 0 is the bottom");
    // Origin (1, 2), 0.5 m cells: the top-left cell is x in [1, 1.5), y in
    // [2.5, 3).
    assert_eq!(g.cell_at(Point::new(1.2, 2.9)), Some((0, 1)));
    assert_eq!(g.state(0, 1), CellState::Occupied);
    assert_eq!(g.state(0, 0), CellState::Free);
    let rings = g.obstacles(UnknownCells::Blocked, false);
    assert_eq!(
        rings,
        vec![vec![
            Point::new(1.0, 2.5),
            Point::new(1.5, 2.5),
            Point::new(1.5, 3.0),
            Point::new(1.0, 3.0)
        ]]
    );
    assert_eq!(g.extent().max, Point::new(2.5, 3.0));
}

#[test]
fn pgm_ascii_and_binary_read_alike() {
    let ascii = decode_image(b"P2\n# a comment\n2 2\n255\n0 205\n254 90\n", "a.pgm").unwrap();
    let mut bytes = b"P5 2 2 255\n".to_vec();
    bytes.extend([0, 205, 254, 90]);
    let binary = decode_image(&bytes, "b.pgm").unwrap();
    assert_eq!(ascii, binary);
    let g = to_grid(&meta(MapMode::Trinary, false), &ascii);
    // Bottom row (254, 90) first, then the top row (0, 205).
    assert_eq!(g.data, vec![0, -1, 100, -1]);
    // A 16-bit binary PGM: maxval 1000, samples big-endian.
    let mut wide = b"P5 2 1 1000\n".to_vec();
    wide.extend([0x03, 0xE8, 0x00, 0x00]);
    let g = to_grid(
        &meta(MapMode::Trinary, false),
        &decode_image(&wide, "w.pgm").unwrap(),
    );
    assert_eq!(g.data, vec![0, 100]);
}

fn png(
    width: u32,
    height: u32,
    colour: png::ColorType,
    depth: png::BitDepth,
    data: &[u8],
) -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, width, height);
        encoder.set_color(colour);
        encoder.set_depth(depth);
        let mut writer = encoder.write_header().unwrap();
        writer.write_image_data(data).unwrap();
    }
    out
}

#[test]
fn png_grey_colour_alpha_and_sixteen_bit() {
    use png::{BitDepth, ColorType};
    let m = meta(MapMode::Trinary, false);
    let read = |bytes: Vec<u8>| to_grid(&m, &decode_image(&bytes, "t.png").unwrap()).data;
    // Greyscale 8-bit, 2 x 1: black, white.
    assert_eq!(
        read(png(2, 1, ColorType::Grayscale, BitDepth::Eight, &[0, 255])),
        vec![100, 0]
    );
    // Greyscale 16-bit: 0x0000 and 0xCDCD (205 in 8 bits: unknown).
    assert_eq!(
        read(png(
            2,
            1,
            ColorType::Grayscale,
            BitDepth::Sixteen,
            &[0, 0, 0xCD, 0xCD]
        )),
        vec![100, -1]
    );
    // 1-bit greyscale expands to 0 and 255.
    assert_eq!(
        read(png(
            2,
            1,
            ColorType::Grayscale,
            BitDepth::One,
            &[0b0100_0000]
        )),
        vec![100, 0]
    );
    // RGB: the mean of the channels.
    assert_eq!(
        read(png(
            2,
            1,
            ColorType::Rgb,
            BitDepth::Eight,
            &[0, 0, 255, 255, 255, 255]
        )),
        vec![100, 0]
    );
    // RGBA in trinary mode: alpha averaged in; an opaque white is free.
    assert_eq!(
        read(png(
            2,
            1,
            ColorType::Rgba,
            BitDepth::Eight,
            &[255, 255, 255, 255, 255, 255, 255, 0]
        )),
        vec![0, -1]
    );
    // Grey and alpha in scale mode: transparent means unknown.
    let s = meta(MapMode::Scale, false);
    let image = decode_image(
        &png(
            2,
            1,
            ColorType::GrayscaleAlpha,
            BitDepth::Eight,
            &[0, 255, 0, 0],
        ),
        "t.png",
    )
    .unwrap();
    assert_eq!(to_grid(&s, &image).data, vec![100, -1]);
}

/// Whether `p` is strictly inside one of the rings.
fn inside_any(rings: &[Vec<Point>], p: Point) -> bool {
    rings.iter().any(|r| ring_contains(r, p))
}

/// A random grid with clumps, lines and single cells, unknown patches and
/// blocked cells on the border.
fn random_grid(seed: u64, width: usize, height: usize) -> OccupancyGrid {
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(seed);
    let density: f64 = rng.gen_range(0.05..0.6);
    let mut data: Vec<i8> = (0..width * height)
        .map(|_| match rng.gen_range(0.0..1.0) {
            x if x < density * 0.8 => 100,
            x if x < density => -1,
            _ => 0,
        })
        .collect();
    // Clumps: copy a cell's value to its right and upper neighbours.
    for _ in 0..rng.gen_range(0..3) {
        for i in 0..(width * height).saturating_sub(width + 1) {
            if rng.gen_bool(0.5) {
                data[i + 1] = data[i];
                data[i + width] = data[i];
            }
        }
    }
    OccupancyGrid {
        width,
        height,
        resolution: 0.1,
        origin: Point::new(-1.3, 0.7),
        data,
    }
}

#[test]
fn traced_polygons_cover_exactly_the_blocked_cells() {
    for seed in 0..60 {
        let (w, h) = (1 + seed as usize % 13, 1 + (seed as usize * 7) % 11);
        let g = random_grid(seed, w, h);
        for unknown in [UnknownCells::Blocked, UnknownCells::Free] {
            let blocked = g.blocked(unknown);
            let rings = g.obstacles(unknown, false);
            for ring in &rings {
                assert_eq!(check_ring(ring), Ok(()), "seed {seed}: {ring:?}");
                assert!(signed_area(ring) > 0.0, "counter-clockwise");
            }
            let area: f64 = rings.iter().map(|r| signed_area(r)).sum();
            let cells = blocked.iter().filter(|&&b| b).count() as f64;
            assert!(
                (area - cells * 0.01).abs() < 1e-9,
                "seed {seed}: pieces overlap or miss"
            );
            for (i, &b) in blocked.iter().enumerate() {
                let centre = grid::centre(&g, i);
                assert_eq!(inside_any(&rings, centre), b, "seed {seed}, cell {i}");
            }
        }
    }
}

#[test]
fn simplified_polygons_are_simple_and_within_half_a_cell() {
    for seed in 0..60 {
        let g = random_grid(seed + 100, 24, 18);
        let traced = g.obstacles(UnknownCells::Blocked, false);
        let simple = g.obstacles(UnknownCells::Blocked, true);
        assert_eq!(traced.len(), simple.len(), "the same pieces");
        for (t, s) in traced.iter().zip(&simple) {
            assert_eq!(check_ring(s), Ok(()), "seed {seed}: {s:?}");
            let edges: Vec<(Point, Point)> =
                (0..t.len()).map(|k| (t[k], t[(k + 1) % t.len()])).collect();
            for (a, b) in edges {
                for f in [0.0, 0.25, 0.5, 0.75] {
                    let p = itags::geometry::lerp(a, b, f);
                    let d = itags::geometry::ring_boundary_distance(s, p);
                    assert!(
                        d <= 0.05 + 1e-9,
                        "seed {seed}: {p} is {d} from the simplified ring"
                    );
                }
            }
        }
    }
}

fn yaml_error(text: &str) -> String {
    read_yaml(text, "m.yaml").unwrap_err().to_string()
}

const GOOD: &str = "image: map.pgm\nresolution: 0.05\norigin: [-1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

#[test]
fn yaml_is_read_as_map_server_writes_it() {
    let m = read_yaml(
        "# saved by map_saver\nimage: \"my map.pgm\"  # quoted\nmode: scale\nresolution: 0.050000\norigin: [-10.000000, -10.000000, 0.000000]\nnegate: 1\noccupied_thresh: 0.65\nfree_thresh: 0.25\n",
        "m.yaml",
    )
    .unwrap();
    assert_eq!(m.image, "my map.pgm");
    assert_eq!((m.resolution, m.origin), (0.05, [-10.0, -10.0, 0.0]));
    assert!(m.negate);
    assert_eq!((m.mode, m.free_thresh), (MapMode::Scale, 0.25));
    assert_eq!(read_yaml(GOOD, "m.yaml").unwrap().mode, MapMode::Trinary);
}

#[test]
fn yaml_errors_name_the_file_the_line_and_the_fix() {
    let cases = [
        (
            GOOD.replace("resolution: 0.05", "resolution: -1"),
            "m.yaml:2: resolution is -1",
        ),
        (
            GOOD.replace("image: map.pgm\n", ""),
            "missing key \"image\"",
        ),
        (
            GOOD.replace("negate: 0", "negate: maybe"),
            "m.yaml:4: negate is \"maybe\"",
        ),
        (GOOD.replace("0.0]", "0.5]"), "m.yaml:3: origin yaw is 0.5"),
        (GOOD.replace("[-1.0, -2.0, 0.0]", "[1, 2]"), "three numbers"),
        (
            format!("{GOOD}mdoe: raw\n"),
            "m.yaml:7: unknown key \"mdoe\"; did you mean \"mode\"?",
        ),
        (
            format!("{GOOD}mode: fancy\n"),
            "mode \"fancy\" is not one of trinary, scale, raw",
        ),
        (format!("{GOOD}  nested: 1\n"), "m.yaml:7: an indented line"),
        (
            format!("{GOOD}negate: 1\n"),
            "m.yaml:7: key \"negate\" appears twice (first on line 4)",
        ),
        (
            GOOD.replace("free_thresh: 0.196", "free_thresh: 0.7"),
            "free_thresh no larger than occupied_thresh",
        ),
        (
            GOOD.replace("origin: [-1.0, -2.0, 0.0]", "origin: [1.0, 2.0,"),
            "must close with ]",
        ),
    ];
    for (text, expected) in cases {
        let message = yaml_error(&text);
        assert!(message.contains(expected), "{message:?} lacks {expected:?}");
    }
    // Unknown keys that are no typo are ignored, as map_server does.
    assert!(read_yaml(&format!("{GOOD}saved_by: someone\n"), "m.yaml").is_ok());
}

#[test]
fn image_errors_name_the_file() {
    let message = decode_image(b"GIF89a", "map.gif").unwrap_err().to_string();
    assert!(
        message.starts_with("map.gif: the image is neither PGM"),
        "{message}"
    );
    let message = decode_image(b"P2 2 2 255 0 1 2", "m.pgm")
        .unwrap_err()
        .to_string();
    assert!(
        message.contains("m.pgm:1: the file ends before the sample 4"),
        "{message}"
    );
    let message = decode_image(b"\x89PNG\r\n\x1a\nbroken", "m.png")
        .unwrap_err()
        .to_string();
    assert!(message.starts_with("m.png: bad PNG"), "{message}");
}

#[test]
fn any_bytes_give_an_image_or_an_error_never_a_panic() {
    let mut valid_pgm = b"P5 4 3 255\n".to_vec();
    valid_pgm.extend([0, 205, 254, 90, 1, 2, 3, 4, 5, 6, 7, 8]);
    let valid_png = png(3, 2, png::ColorType::Rgba, png::BitDepth::Sixteen, &[7; 48]);
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(9);
    for round in 0..400 {
        let mut bytes = if round % 2 == 0 {
            valid_pgm.clone()
        } else {
            valid_png.clone()
        };
        // Cut short, then change a few bytes.
        bytes.truncate(rng.gen_range(0..=bytes.len()));
        for _ in 0..rng.gen_range(0..4) {
            if !bytes.is_empty() {
                let k = rng.gen_range(0..bytes.len());
                bytes[k] = rng.r#gen();
            }
        }
        if let Ok(image) = decode_image(&bytes, "x") {
            let g = to_grid(&meta(MapMode::Scale, false), &image);
            assert_eq!(g.data.len(), image.width * image.height);
        }
        let alphabet = b"ab:#[], '\"\n -0.5e\t";
        let text: String = (0..rng.gen_range(0..80))
            .map(|_| alphabet[rng.gen_range(0..alphabet.len())] as char)
            .collect();
        let _ = read_yaml(&format!("{GOOD}{text}"), "x");
        let _ = read_yaml(&text, "x");
    }
}

/// A map in `dir` from text rows (top first; `#` occupied, `?` unknown,
/// `.` free) with 1 m cells and its lower-left corner at the origin.
fn map_file(dir: &Path, rows: &[&str]) -> PathBuf {
    let pixels = rows
        .iter()
        .flat_map(|r| {
            r.chars().map(|c| match c {
                '#' => 0u8,
                '?' => 205,
                _ => 254,
            })
        })
        .collect();
    let image = itags::domain::indoor::GreyImage {
        width: rows[0].len(),
        height: rows.len(),
        pixels,
    };
    write_ros_map(dir, "depot", &image, 1.0, Point::new(0.0, 0.0)).unwrap()
}

fn problem(map: &str, robots: &str, tasks: &str) -> String {
    format!(
        r#"{{"format": "itags-problem/1", "name": "p", "traits": ["carry"],
"map": {map},
"species": [{{"name": "bot", "traits": {{"carry": 1}}, "speed": 1, "radius": 0.3, "space": "ground"}},
            {{"name": "drone", "traits": {{"carry": 1}}, "speed": 1, "space": "air"}}],
"robots": [{robots}],
"tasks": [{tasks}]}}"#
    )
}

const ROWS: &[&str] = &[
    "??????????",
    "?........?",
    "?.######.?",
    "?........?",
    "??????????",
];

fn errors(dir: &Path, text: &str) -> Vec<String> {
    match Problem::parse(text, Some(dir)) {
        Ok(_) => Vec::new(),
        Err(report) => report.diagnostics.iter().map(|d| d.to_string()).collect(),
    }
}

#[test]
fn validation_names_the_cell_and_the_map_file() {
    let dir = folder("validation");
    map_file(&dir, ROWS);
    let map = r#"{"ros": "depot.yaml"}"#;
    let task = r#"{"name": "t", "requires": {"carry": 1}, "duration": 1, "from": [1.5, 1.5]}"#;
    let at = |x: f64, y: f64| format!(r#"{{"name": "bot-1", "species": "bot", "at": [{x}, {y}]}}"#);
    let found = errors(&dir, &problem(map, &at(3.5, 2.5), task));
    assert!(
        found.iter().any(|m| m
            .contains("robot cannot start at (3.5, 2.5): it is in an occupied cell of depot.yaml")
            && m.contains("robot \"bot-1\"")),
        "{found:?}"
    );
    let found = errors(&dir, &problem(map, &at(0.5, 2.5), task));
    assert!(
        found
            .iter()
            .any(|m| m.contains("in an unknown cell of depot.yaml")
                && m.contains("\"unknown\": \"free\"")),
        "{found:?}"
    );
    let found = errors(&dir, &problem(map, &at(3.5, 1.8), task));
    assert!(
        found.iter().any(|m| m.contains("within radius 0.3 of an occupied cell of depot.yaml (0.2 m away)")),
        "{found:?}"
    );
    let bad_task = r#"{"name": "t", "requires": {"carry": 1}, "duration": 1, "from": [4.5, 2.5]}"#;
    let found = errors(&dir, &problem(map, &at(1.5, 1.5), bad_task));
    assert!(
        found.iter().any(|m| m.contains("tasks[0].from")
            && m.contains("bot: it is in an occupied cell of depot.yaml")),
        "{found:?}"
    );
    // With "blocks": ["ground"] the drone flies over the cells, so the task
    // above a wall is fine (the drone can do it).
    let ground = r#"{"ros": "depot.yaml", "blocks": ["ground"]}"#;
    let robots = format!(
        r#"{}, {{"name": "dr-1", "species": "drone", "at": [1.5, 1.5]}}"#,
        at(1.5, 1.5)
    );
    assert_eq!(
        errors(&dir, &problem(ground, &robots, bad_task)),
        Vec::<String>::new()
    );
    // Unknown cells freed.
    let free = r#"{"ros": "depot.yaml", "unknown": "free"}"#;
    let found = errors(&dir, &problem(free, &at(0.5, 2.5), task));
    assert!(
        found.iter().all(|m| !m.contains("unknown cell")),
        "{found:?}"
    );
}

#[test]
fn map_keys_are_checked() {
    let dir = folder("keys");
    map_file(&dir, ROWS);
    let robot = r#"{"name": "bot-1", "species": "bot", "at": [1.5, 1.5]}"#;
    let task = r#"{"name": "t", "requires": {"carry": 1}, "duration": 1, "from": [1.5, 3.5]}"#;
    let cases = [
        (
            r#"{"ros": "depot.yaml", "unknown": "maybe"}"#,
            "\"unknown\" is \"maybe\"; it must be blocked or free",
        ),
        (
            r#"{"ros": "depot.yaml", "format": "robocup-gml"}"#,
            "cannot be combined",
        ),
        (r#"{"ros": "nowhere.yaml"}"#, "does not exist"),
        (
            r#"{"ros": "depot.yaml", "blocks": []}"#,
            "\"blocks\" is empty",
        ),
        (
            r#"{"bounds": {"min": [0, 0], "max": [9, 9]}, "unknown": "free"}"#,
            "\"unknown\" is only read with a ROS map",
        ),
        (
            r#"{"file": "depot.yaml", "format": "ros"}"#,
            "\"map\": {\"ros\": \"map.yaml\"}",
        ),
        (
            r#"{"ros": "depot.yaml", "unknwn": "free"}"#,
            "did you mean \"unknown\"?",
        ),
    ];
    for (map, expected) in cases {
        let found = errors(&dir, &problem(map, robot, task));
        assert!(
            found.iter().any(|m| m.contains(expected)),
            "{map}: {found:?} lacks {expected:?}"
        );
    }
    // A broken image: the message names the image file.
    std::fs::write(dir.join("depot.pgm"), b"P5 10 5 255\n").unwrap();
    let found = errors(&dir, &problem(r#"{"ros": "depot.yaml"}"#, robot, task));
    assert!(
        found
            .iter()
            .any(|m| m.contains("map.ros: cannot load the map")
                && m.contains("depot.pgm: the image data is 0 bytes")),
        "{found:?}"
    );
}

#[test]
fn a_problem_with_a_ros_map_round_trips() {
    let dir = folder("roundtrip");
    map_file(&dir, ROWS);
    let robot = r#"{"name": "bot-1", "species": "bot", "at": [1.5, 1.5]}"#;
    let task = r#"{"name": "t", "requires": {"carry": 1}, "duration": 1, "from": [8.5, 3.5]}"#;
    for map in [
        r#"{"ros": "depot.yaml"}"#,
        r#"{"ros": "depot.yaml", "blocks": ["ground", "air"], "unknown": "free"}"#,
    ] {
        let (p, warnings) = Problem::parse(&problem(map, robot, task), Some(&dir))
            .unwrap_or_else(|r| panic!("{}", r.render(None)));
        assert!(warnings.is_empty(), "{warnings:?}");
        let Map::File { geometry, .. } = p.map() else {
            panic!("a map file")
        };
        assert!(!geometry.obstacles.is_empty());
        let json = p.to_json();
        assert!(json.contains("\"ros\": \"depot.yaml\""), "{json}");
        let (back, _) = Problem::parse(&json, Some(&dir)).unwrap();
        assert_eq!(back, p);
        assert_eq!(back.to_json(), json, "byte-stable");
    }
}

/// The depot example (examples/maps/ros-depot) is what `indoor` draws with
/// these settings; `ITAGS_WRITE_EXAMPLES=1` writes it again.
#[test]
fn the_depot_example_is_what_its_generator_draws() {
    let image = indoor(&IndoorMap::small(), 3);
    let yaml = yaml_text("depot.pgm", 0.05, Point::new(0.0, 0.0));
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/maps/ros-depot");
    if std::env::var_os("ITAGS_WRITE_EXAMPLES").is_some() {
        std::fs::write(dir.join("depot.pgm"), pgm_bytes(&image)).unwrap();
        std::fs::write(dir.join("depot.yaml"), &yaml).unwrap();
    }
    assert_eq!(
        std::fs::read(dir.join("depot.pgm")).unwrap(),
        pgm_bytes(&image)
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("depot.yaml")).unwrap(),
        yaml
    );
}

/// On a small indoor map, visibility paths are no longer than 8-connected
/// grid paths between the same cell centres (the grid inflated by the
/// radius and 1.5 cells, so that its paths are free for the polygons too),
/// and pass the verifier.
#[test]
fn paths_are_no_longer_than_grid_paths_and_verify() {
    let dir = folder("grid-paths");
    let res = 0.05;
    let image = indoor(&IndoorMap::small(), 11);
    let yaml = write_ros_map(&dir, "depot", &image, res, Point::new(0.0, 0.0)).unwrap();
    let g = ros::load(&yaml).unwrap();
    for radius in [0.0, 0.1, 0.2] {
        let clear = grid::clear_cells(&g, UnknownCells::Blocked, radius + 1.5 * res);
        let part = grid::largest_part(&g, &clear);
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(5);
        let start = part[0];
        let text = problem(r#"{"ros": "depot.yaml"}"#, "", "")
            .replace("\"radius\": 0.3", &format!("\"radius\": {radius}"))
            .replace(
                "\"robots\": []",
                &format!(
                    r#""robots": [{{"name": "bot-1", "species": "bot", "at": [{}, {}]}}]"#,
                    grid::centre(&g, start).x,
                    grid::centre(&g, start).y
                ),
            );
        let (p, _) =
            Problem::parse(&text, Some(&dir)).unwrap_or_else(|r| panic!("{}", r.render(None)));
        let motion = Motion::new(&p, PlannerKind::Visibility, 0);
        let space = motion.free_space(SpeciesId(0));
        for _ in 0..20 {
            let (from, to) = (
                part[rng.gen_range(0..part.len())],
                part[rng.gen_range(0..part.len())],
            );
            let (dist, parent) = grid::dijkstra(&g, &clear, from);
            let (a, b) = (grid::centre(&g, from), grid::centre(&g, to));
            // The grid path is free for the polygons too.
            let mut k = to;
            while parent[k] != usize::MAX {
                let (u, v) = (grid::centre(&g, parent[k]), grid::centre(&g, k));
                assert!(
                    space.segment_free(u, v),
                    "radius {radius}: grid step {u} -> {v}"
                );
                k = parent[k];
            }
            // Cell centres, and the cells' lower-left corners, which lie in
            // line with walls (a corner is within 0.71 cells of its centre).
            let corner = |q: Point| Point::new(q.x - res / 2.0, q.y - res / 2.0);
            for (a, b, slack) in [(a, b, 0.0), (corner(a), corner(b), res * 2f64.sqrt())] {
                let plan = |from: Point, to: Point| {
                    let path = motion
                        .plan(SpeciesId(0), from, to)
                        .unwrap_or_else(|e| panic!("radius {radius}: {from} -> {to}: {e}"));
                    itags::solution::verify::check_path(&p, SpeciesId(0), &path)
                        .unwrap_or_else(|v| panic!("radius {radius}: {from} -> {to}: {v:?}"));
                    polyline_length(&path)
                };
                let (there, back) = (plan(a, b), plan(b, a));
                assert!(
                    there <= dist[to] + slack + 1e-9,
                    "radius {radius}: {a} -> {b}: itags {there} > grid {}",
                    dist[to]
                );
                assert!(
                    (there - back).abs() < 1e-6,
                    "radius {radius}: {a} <-> {b}: {there} one way, {back} back"
                );
            }
        }
        // Points exactly in line with the grown walls, a few cells from a
        // corner node (where the node's own slack once tipped the line into
        // the obstacle): paths between them are as long either way.
        let ideal = |v: f64| (v / res).round() * res;
        let aligned: Vec<Point> = space
            .corners()
            .iter()
            .enumerate()
            .filter(|(k, _)| k % 5 == 0)
            .flat_map(|(k, c)| {
                let d = (1 + k % 4) as f64 * res;
                let (x, y) = (ideal(c.at.x), ideal(c.at.y));
                [Point::new(x, y - d), Point::new(x + d, y)]
            })
            .filter(|&q| space.point_free(q))
            .take(40)
            .collect();
        for w in aligned.windows(2) {
            let (there, back) = (
                motion.plan(SpeciesId(0), w[0], w[1]),
                motion.plan(SpeciesId(0), w[1], w[0]),
            );
            match (there, back) {
                (Ok(t), Ok(b)) => assert!(
                    (polyline_length(&t) - polyline_length(&b)).abs() < 1e-6,
                    "radius {radius}: {} <-> {}: {t:?} one way, {b:?} back",
                    w[0],
                    w[1]
                ),
                (t, b) => assert_eq!(
                    t.is_ok(),
                    b.is_ok(),
                    "radius {radius}: {} <-> {}: {t:?} / {b:?}",
                    w[0],
                    w[1]
                ),
            }
        }
    }
}
