//! Where a plan's passes lie on screen, for a renderer that draws them:
//! which sibling rectangles overlap (a technique without a stencil needs
//! them apart) and which pass shows at a pixel.
//!
//! ```text
//! overlapping_children(P)         the first pair of P's children whose scissors share a pixel
//! overlapping_children_among(P,k) the same among the children k keeps
//! deepest_pass_at(p)              down the tree from the camera, the child whose region holds p
//! ```

use alloc::vec::Vec;

use crate::glam::Vec2;

use super::{Pass, Plan, region};

impl Plan {
    /// The first two children of pass `parent` whose scissor rectangles
    /// overlap on screen
    /// ([`ScissorRect::overlaps`](crate::ScissorRect::overlaps): they share
    /// a pixel), as pass indices `(a, b)` with `a` before `b` in
    /// `children`; `None` when the children's rectangles are pairwise apart,
    /// or `parent` is out of range.
    ///
    /// ```text
    /// pairs (children[i], children[j]), i < j, in order of i then j
    /// first with passes[children[i]].scissor.overlaps(&passes[children[j]].scissor)
    /// ```
    ///
    /// A technique that draws sibling reflections without a stencil (each in
    /// its rectangle) needs them apart: this names the pair that is not.
    ///
    /// ```
    /// use speculum::{DepthRange, look_at, perspective, glam::{UVec2, Vec3}};
    /// use speculum::plan::{build, Budgets, Camera, Mirror};
    ///
    /// let view = look_at(Vec3::new(0.0, 1.0, 4.0), Vec3::new(0.0, 1.0, 0.0), Vec3::Y).unwrap();
    /// let proj = perspective(1.2, 1.0, 0.1, 100.0, DepthRange::ZeroToOne).unwrap();
    /// let camera = Camera::new(view, proj, UVec2::new(64, 64), DepthRange::ZeroToOne).unwrap();
    /// // Two panes of the wall z = -2, facing +z: x in [-2, -1] and [1, 2],
    /// // apart on screen; then a third, x in [-1.5, 1.5], a little in front.
    /// let pane = |x0: f32, x1: f32, z: f32| Mirror::new(vec![
    ///     Vec3::new(x0, 0.5, z), Vec3::new(x1, 0.5, z),
    ///     Vec3::new(x1, 1.5, z), Vec3::new(x0, 1.5, z)], Vec3::splat(0.9)).unwrap();
    /// let apart = build(&camera, &[pane(-2.0, -1.0, -2.0), pane(1.0, 2.0, -2.0)], 1,
    ///                  &Budgets::default()).unwrap();
    /// assert_eq!(apart.overlapping_children(0), None);
    /// let overlapping = build(&camera, &[pane(-2.0, -1.0, -2.0), pane(1.0, 2.0, -2.0),
    ///                                   pane(-1.5, 1.5, -1.9)], 1, &Budgets::default()).unwrap();
    /// let (a, b) = overlapping.overlapping_children(0).unwrap();
    /// let passes = overlapping.passes();
    /// // The middle pane (mirror 2) overlaps the left one (mirror 0) first.
    /// assert_eq!((passes[a].mirror(), passes[b].mirror()), (Some(0), Some(2)));
    /// ```
    pub fn overlapping_children(&self, parent: usize) -> Option<(usize, usize)> {
        self.overlapping_children_among(parent, |_| true)
    }

    /// [`Plan::overlapping_children`] among the children `keep` accepts
    /// (by pass id): a renderer that draws some children another way asks
    /// whether the rest overlap.
    ///
    /// ```
    /// use speculum::{DepthRange, look_at, perspective, glam::{UVec2, Vec3}};
    /// use speculum::plan::{build, Budgets, Camera, Mirror};
    ///
    /// let view = look_at(Vec3::new(0.0, 1.0, 4.0), Vec3::new(0.0, 1.0, 0.0), Vec3::Y).unwrap();
    /// let proj = perspective(1.2, 1.0, 0.1, 100.0, DepthRange::ZeroToOne).unwrap();
    /// let camera = Camera::new(view, proj, UVec2::new(64, 64), DepthRange::ZeroToOne).unwrap();
    /// let pane = |x0: f32, x1: f32, z: f32| Mirror::new(vec![
    ///     Vec3::new(x0, 0.5, z), Vec3::new(x1, 0.5, z),
    ///     Vec3::new(x1, 1.5, z), Vec3::new(x0, 1.5, z)], Vec3::splat(0.9)).unwrap();
    /// let plan = build(&camera, &[pane(-2.0, -1.0, -2.0), pane(1.0, 2.0, -2.0),
    ///                            pane(-1.5, 1.5, -1.9)], 1, &Budgets::default()).unwrap();
    /// let passes = plan.passes();
    /// // Without the middle pane (mirror 2) the other two are apart.
    /// let not_middle = |id: usize| passes[id].mirror() != Some(2);
    /// assert_eq!(plan.overlapping_children_among(0, not_middle), None);
    /// assert!(plan.overlapping_children_among(0, |_| true).is_some());
    /// ```
    pub fn overlapping_children_among(
        &self,
        parent: usize,
        keep: impl Fn(usize) -> bool,
    ) -> Option<(usize, usize)> {
        let children: Vec<usize> = self
            .passes
            .get(parent)?
            .children
            .iter()
            .copied()
            .filter(|&c| keep(c))
            .collect();
        children.iter().enumerate().find_map(|(i, &a)| {
            let ra = self.passes.get(a)?.scissor;
            children[i + 1..]
                .iter()
                .find(|&&b| {
                    self.passes
                        .get(b)
                        .is_some_and(|pb| ra.overlaps(&pb.scissor))
                })
                .map(|&b| (a, b))
        })
    }

    /// The deepest pass whose region contains the pixel-space point `p`
    /// (following the tree from the camera), i.e. the pass whose image shows
    /// at that point.
    pub fn deepest_pass_at(&self, p: Vec2) -> &Pass {
        let mut pass = &self.passes[0];
        'descend: loop {
            for &c in &pass.children {
                if region::contains(&self.passes[c].region, p) {
                    pass = &self.passes[c];
                    continue 'descend;
                }
            }
            return pass;
        }
    }
}
