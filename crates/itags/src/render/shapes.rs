//! Marker shapes: one per species for robots (circle, triangle, diamond,
//! ...; past six species they repeat), and the task square.

use std::fmt::Write;

/// Corners of the shapes after the circle, as (count, turn of the first
/// corner from straight up, in turns), scaled to look the size of the
/// circle.
const SHAPES: [(usize, f64, f64); 5] = [
    (3, 0.0, 1.3),  // triangle
    (4, 0.0, 1.25), // diamond
    (3, 0.5, 1.3),  // triangle, upside down
    (5, 0.0, 1.15), // pentagon
    (6, 0.0, 1.1),  // hexagon
];

/// How many different robot shapes there are.
pub const SHAPE_COUNT: usize = SHAPES.len() + 1;

/// A robot marker for species number `species`, centred at (`x`, `y`),
/// about `r` in radius, filled with `fill`, outlined in black.
pub fn robot_marker(species: usize, x: f64, y: f64, r: f64, fill: &str) -> String {
    let style = format!(r##"fill="{fill}" stroke="#000" stroke-width="0.6""##);
    match species % SHAPE_COUNT {
        0 => format!(r#"<circle cx="{x:.2}" cy="{y:.2}" r="{r}" {style}/>"#),
        k => {
            let (corners, start, grow) = SHAPES[k - 1];
            let mut points = String::new();
            for i in 0..corners {
                let turn = (start + i as f64 / corners as f64) * std::f64::consts::TAU;
                let _ = write!(
                    points,
                    "{}{:.2},{:.2}",
                    if i == 0 { "" } else { " " },
                    x + r * grow * turn.sin(),
                    y - r * grow * turn.cos()
                );
            }
            format!(r#"<polygon points="{points}" {style}/>"#)
        }
    }
}

/// The task marker: a square of side `side` centred at (`x`, `y`).
pub fn task_marker(x: f64, y: f64, side: f64) -> String {
    format!(
        r##"<rect x="{:.2}" y="{:.2}" width="{side}" height="{side}" fill="#e08000" stroke="#603000"/>"##,
        x - side / 2.0,
        y - side / 2.0
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_of_the_first_species_has_its_own_shape() {
        let shapes: Vec<String> = (0..SHAPE_COUNT)
            .map(|s| robot_marker(s, 0.0, 0.0, 4.0, "#000000"))
            .collect();
        for (i, a) in shapes.iter().enumerate() {
            for b in &shapes[i + 1..] {
                assert_ne!(a, b);
            }
        }
        // A triangle has 3 corners, the hexagon 6; past them shapes repeat.
        assert_eq!(shapes[1].matches(',').count(), 3);
        assert_eq!(shapes[5].matches(',').count(), 6);
        assert_eq!(
            robot_marker(SHAPE_COUNT, 0.0, 0.0, 4.0, "#000000"),
            shapes[0]
        );
    }
}
