//! Greedy label placement: each label, in the order given, takes the first
//! of a fixed list of positions around its point whose box meets no label
//! already placed, no marker and stays inside the picture, and is no
//! nearer to another marker than to its own point (so that it is not read
//! as that marker's; past [`CLEARANCE`], where a leader line says which
//! point it names, any distance will do); failing that, the first that only meets markers;
//! failing that, the position overlapping least. Further-out positions get
//! a leader line back to the point.
//!
//! The positions, nearest first: right of the point, left, above, below,
//! then the four diagonals, each [`GAP`] from the point; then the same
//! eight again [`RING_STEP`] further out, and so on for [`RINGS`] rings.
//!
//! ```
//! use itags::geometry::{Point, Rect};
//! use itags::render::labels::{place, Label};
//! let area = Rect { min: Point::new(0.0, 0.0), max: Point::new(200.0, 100.0) };
//! let label = Label { at: Point::new(100.0, 50.0), width: 40.0, height: 10.0 };
//! let placed = place(&[label, label], &[], area);
//! // The first sits right of the point; the second, finding that taken, left.
//! assert_eq!(placed[0].frame.min, Point::new(106.0, 45.0));
//! assert_eq!(placed[1].frame.max, Point::new(94.0, 55.0));
//! assert!(!placed[0].leader && !placed[1].leader);
//! ```

use crate::geometry::{Point, Rect};

/// Room between a point and its label's box: more than a marker's half
/// size, so a label clears its own marker.
pub const GAP: f64 = 6.0;
/// How much further out each ring of positions is.
pub const RING_STEP: f64 = 12.0;
/// Rings of positions tried, the first beside the point.
pub const RINGS: usize = 16;

/// How near another marker a label with a leader line may come: the line
/// says which point it names, so only hugging another marker misleads.
pub const CLEARANCE: f64 = 8.0;

/// Directions tried in each ring: right, left, above, below, then the
/// diagonals (picture coordinates: y grows downwards).
const DIRECTIONS: [(i8, i8); 8] = [
    (1, 0),
    (-1, 0),
    (0, -1),
    (0, 1),
    (1, -1),
    (-1, -1),
    (1, 1),
    (-1, 1),
];

/// A label to place: the point it names and the size of its box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Label {
    /// The point named.
    pub at: Point,
    /// Width of the box.
    pub width: f64,
    /// Height of the box.
    pub height: f64,
}

/// Where a label went.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placed {
    /// Its box.
    pub frame: Rect,
    /// Whether it sits away from its point, so a line should join them.
    pub leader: bool,
    /// Whether its box meets no other label and stays inside the area.
    pub clear: bool,
}

impl Placed {
    /// The point of the box nearest to `p`: where a leader line from `p`
    /// ends.
    pub fn nearest(&self, p: Point) -> Point {
        Point::new(
            p.x.clamp(self.frame.min.x, self.frame.max.x),
            p.y.clamp(self.frame.min.y, self.frame.max.y),
        )
    }
}

/// Places `labels` in order inside `area`, avoiding each other and, where
/// possible, the `markers`' boxes. Deterministic: the same input gives the
/// same placement.
pub fn place(labels: &[Label], markers: &[Rect], area: Rect) -> Vec<Placed> {
    let mut placed: Vec<Placed> = Vec::with_capacity(labels.len());
    for label in labels {
        let candidates: Vec<(Rect, bool)> = (0..RINGS)
            .flat_map(|ring| {
                DIRECTIONS
                    .iter()
                    .map(move |&d| (candidate(label, GAP + ring as f64 * RING_STEP, d), ring > 0))
            })
            .collect();
        let costs: Vec<Cost> = candidates
            .iter()
            .map(|(frame, _)| Cost::of(frame, label.at, &placed, markers, area))
            .collect();
        // Free of everything and nearest its own point; else free of
        // everything; else free of labels, over markers; else least
        // overlap. Ties go to the earlier (nearer) position.
        let free = |c: &Cost| c.labels == 0.0 && c.outside == 0.0 && c.markers == 0.0;
        let choice = costs
            .iter()
            .position(|c| free(c) && !c.ambiguous)
            .or_else(|| costs.iter().position(free))
            .or_else(|| {
                costs
                    .iter()
                    .position(|c| c.labels == 0.0 && c.outside == 0.0)
            })
            .unwrap_or_else(|| {
                (0..costs.len())
                    .min_by(|&a, &b| costs[a].total().total_cmp(&costs[b].total()))
                    .unwrap_or(0)
            });
        let (frame, leader) = candidates[choice];
        placed.push(Placed {
            frame,
            leader,
            clear: costs[choice].labels == 0.0 && costs[choice].outside == 0.0,
        });
    }
    placed
}

/// The box of `label` put `distance` from its point in `direction`.
fn candidate(label: &Label, distance: f64, (dx, dy): (i8, i8)) -> Rect {
    let (w, h, p) = (label.width, label.height, label.at);
    let x = match dx {
        1 => p.x + distance,
        -1 => p.x - distance - w,
        _ => p.x - w / 2.0,
    };
    let y = match dy {
        1 => p.y + distance,
        -1 => p.y - distance - h,
        _ => p.y - h / 2.0,
    };
    Rect {
        min: Point::new(x, y),
        max: Point::new(x + w, y + h),
    }
}

/// How badly a position overlaps: areas shared with labels and markers,
/// the area outside the picture, and whether a marker other than the
/// label's own is nearer to it than its point.
struct Cost {
    labels: f64,
    markers: f64,
    outside: f64,
    ambiguous: bool,
}

impl Cost {
    fn of(frame: &Rect, at: Point, placed: &[Placed], markers: &[Rect], area: Rect) -> Cost {
        let inside = overlap(frame, &area);
        let own = gap(frame, &Rect { min: at, max: at });
        Cost {
            labels: placed.iter().map(|p| overlap(frame, &p.frame)).sum(),
            markers: markers.iter().map(|m| overlap(frame, m)).sum(),
            outside: frame.width() * frame.height() - inside,
            ambiguous: markers
                .iter()
                .any(|m| !contains(m, at) && gap(frame, m) < own.min(CLEARANCE)),
        }
    }

    /// Covering a marker matters less than covering a label or leaving the
    /// picture.
    fn total(&self) -> f64 {
        self.labels + self.outside + 0.25 * self.markers
    }
}

/// The distance between two boxes (0 when they meet).
fn gap(a: &Rect, b: &Rect) -> f64 {
    let dx = (a.min.x - b.max.x).max(b.min.x - a.max.x).max(0.0);
    let dy = (a.min.y - b.max.y).max(b.min.y - a.max.y).max(0.0);
    dx.hypot(dy)
}

fn contains(r: &Rect, p: Point) -> bool {
    (r.min.x..=r.max.x).contains(&p.x) && (r.min.y..=r.max.y).contains(&p.y)
}

/// The area two boxes share.
pub fn overlap(a: &Rect, b: &Rect) -> f64 {
    let w = a.max.x.min(b.max.x) - a.min.x.max(b.min.x);
    let h = a.max.y.min(b.max.y) - a.min.y.max(b.min.y);
    if w > 0.0 && h > 0.0 { w * h } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Rect {
        Rect {
            min: Point::new(x0, y0),
            max: Point::new(x1, y1),
        }
    }

    fn label(x: f64, y: f64, width: f64) -> Label {
        Label {
            at: Point::new(x, y),
            width,
            height: 10.0,
        }
    }

    fn area() -> Rect {
        rect(0.0, 0.0, 400.0, 300.0)
    }

    #[test]
    fn labels_at_one_point_go_round_it_then_further_out() {
        let labels = vec![label(200.0, 150.0, 50.0); 12];
        let placed = place(&labels, &[], area());
        for (i, a) in placed.iter().enumerate() {
            assert!(a.clear, "{i}");
            for b in &placed[i + 1..] {
                assert_eq!(overlap(&a.frame, &b.frame), 0.0, "{a:?} {b:?}");
            }
        }
        // Right, left, above, below beside the point; then diagonals, of
        // which the first (above right) meets nothing.
        assert_eq!(placed[0].frame.min, Point::new(206.0, 145.0));
        assert_eq!(placed[1].frame.max.x, 194.0);
        assert_eq!(placed[2].frame.max.y, 144.0);
        assert_eq!(placed[3].frame.min.y, 156.0);
        assert!(placed[..4].iter().all(|p| !p.leader));
        // Past what fits beside the point, labels need leader lines.
        assert!(placed.iter().any(|p| p.leader));
    }

    #[test]
    fn a_label_avoids_markers_and_the_edge() {
        // A marker right of the point: the label goes left. At the right
        // edge the label cannot go right either.
        let marker = rect(205.0, 140.0, 215.0, 160.0);
        let placed = place(&[label(200.0, 150.0, 50.0)], &[marker], area());
        assert_eq!(placed[0].frame.max.x, 194.0);
        let placed = place(&[label(390.0, 150.0, 50.0)], &[], area());
        assert_eq!(placed[0].frame.max.x, 384.0);
    }

    #[test]
    fn a_label_is_not_put_nearer_another_marker_than_its_point() {
        // Another marker just above where the box right of the point
        // would be (y 145 to 155 from x = 206): 4 units from that box,
        // nearer than the point's 6, so the label goes left.
        let other = rect(230.0, 136.0, 240.0, 141.0);
        let placed = place(&[label(200.0, 150.0, 50.0)], &[other], area());
        assert_eq!(placed[0].frame.max.x, 194.0);
        // Its own marker does not count.
        let own = rect(195.0, 145.0, 205.0, 155.0);
        let placed = place(&[label(200.0, 150.0, 50.0)], &[own], area());
        assert_eq!(placed[0].frame.min.x, 206.0);
    }

    #[test]
    fn a_label_with_a_leader_keeps_clear_of_other_markers() {
        // In an area too narrow for anything but above or below the
        // point, with markers there: 30 units above, the label would be 5
        // from a marker, nearer than to its point but with a leader line;
        // it goes on to 42 units above, 17 clear.
        let narrow = rect(150.0, 0.0, 250.0, 300.0);
        let above = rect(195.0, 125.0, 205.0, 135.0);
        let below = rect(195.0, 165.0, 205.0, 175.0);
        let placed = place(&[label(200.0, 150.0, 60.0)], &[above, below], narrow);
        assert_eq!(placed[0].frame.max.y, 108.0);
        let p = placed[0];
        assert!(p.leader && p.clear, "{p:?}");
        for m in [above, below] {
            assert!(gap(&p.frame, &m) >= CLEARANCE, "{p:?} hugs {m:?}");
        }
    }

    #[test]
    fn covering_a_marker_beats_covering_a_label() {
        // Markers everywhere near the point: the label lands on a marker
        // rather than on the first label.
        let everywhere = rect(0.0, 0.0, 400.0, 300.0);
        let placed = place(
            &[label(200.0, 150.0, 50.0), label(200.0, 150.0, 50.0)],
            &[everywhere],
            area(),
        );
        assert!(placed[0].clear && placed[1].clear);
        assert_eq!(overlap(&placed[0].frame, &placed[1].frame), 0.0);
    }

    #[test]
    fn with_no_room_a_label_goes_where_it_overlaps_least() {
        // An area just the size of one label: the second label overlaps,
        // and is marked so; it still goes somewhere near.
        let tight = rect(200.0, 140.0, 260.0, 160.0);
        let placed = place(
            &[label(200.0, 150.0, 50.0), label(200.0, 150.0, 50.0)],
            &[],
            tight,
        );
        assert!(placed[0].clear);
        assert!(!placed[1].clear);
        assert!(placed[1].frame.min.x >= 100.0 && placed[1].frame.max.x <= 360.0);
    }

    #[test]
    fn the_same_input_gives_the_same_placement() {
        let labels: Vec<Label> = (0..30)
            .map(|i| label(100.0 + (i % 5) as f64 * 3.0, 100.0, 30.0 + i as f64))
            .collect();
        assert_eq!(place(&labels, &[], area()), place(&labels, &[], area()));
    }

    #[test]
    fn a_leader_ends_at_the_nearest_point_of_the_box() {
        let p = Placed {
            frame: rect(10.0, 10.0, 20.0, 20.0),
            leader: true,
            clear: true,
        };
        assert_eq!(p.nearest(Point::new(0.0, 15.0)), Point::new(10.0, 15.0));
        assert_eq!(p.nearest(Point::new(30.0, 30.0)), Point::new(20.0, 20.0));
    }
}
