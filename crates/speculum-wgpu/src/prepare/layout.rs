//! Where each drawable of a prepared scene is in its [`crate::low_level::GpuScene`]:
//! the one definition of the drawable layout, so no module computes an
//! index by hand.
//!
//! ```text
//! object drawables   k                            scene object k
//!                    objects + k                  ray-cast covering mesh k (sphere mirrors, water)
//!                    objects + ray_cast + k       virtual-vertex refined object k
//!                    objects + ray_cast + refined + j   sphere level of detail j
//!                                                 (SceneDrawables::sphere_lods)
//! mirror drawables   m                            planar surface m in the weight of its
//!                                                 reflection (transmittance for a portal)
//!                    mirrors + m                  planar surface m in black
//!                    2 mirrors + m                planar surface m in the background colour
//!                                                 (window fill)
//!                    3 mirrors                    the virtual-vertex surface, in black
//! planar surfaces    i < mirrors - portals        scene mirror i
//!                    mirrors - portals + i        scene portal i (its entry rectangle)
//! ```

use core::ops::Range;

use speculum::plan::Surface;

/// The drawable layout of a prepared scene (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct DrawableLayout {
    /// Scene objects.
    pub objects: usize,
    /// Ray-cast covering meshes.
    pub ray_cast: usize,
    /// Refined objects of the virtual-vertex method.
    pub refined: usize,
    /// Sphere levels of detail.
    pub lods: usize,
    /// Planar surfaces: the scene's mirrors, then its portals.
    pub mirrors: usize,
    /// Of [`mirrors`](Self::mirrors), the portals (the last ones).
    pub portals: usize,
    /// Whether the virtual-vertex surface is uploaded.
    pub curved_surface: bool,
}

impl DrawableLayout {
    /// Object drawable of scene object `k`.
    pub fn object(&self, k: usize) -> usize {
        k
    }

    /// Object drawable of ray-cast covering mesh `k`.
    pub fn ray_cast(&self, k: usize) -> usize {
        self.objects + k
    }

    /// The object drawables of the refined objects.
    pub fn refined(&self) -> Range<usize> {
        let first = self.objects + self.ray_cast;
        first..first + self.refined
    }

    /// Object drawable of sphere level of detail `j`.
    pub fn lod(&self, j: usize) -> usize {
        self.objects + self.ray_cast + self.refined + j
    }

    /// The planar surface (the `m` of [`mirror`](Self::mirror),
    /// [`black`](Self::black), [`window`](Self::window)) of a plan's
    /// surface: mirror `i` is surface `i`, portal `i` comes after the
    /// mirrors.
    pub fn surface(&self, surface: Surface) -> usize {
        match surface {
            Surface::Mirror(i) => i,
            Surface::Portal(i) => self.mirrors - self.portals + i,
        }
    }

    /// The planar surface of each step of `path` ([`surface`](Self::surface)):
    /// a path's key, its mirror path when it holds no portal.
    pub fn path(&self, path: &[Surface]) -> Vec<usize> {
        path.iter().map(|&s| self.surface(s)).collect()
    }

    /// Mirror drawable of planar surface `m` in the weight of its reflection.
    pub fn mirror(&self, m: usize) -> usize {
        m
    }

    /// Mirror drawable of planar surface `m` in black.
    pub fn black(&self, m: usize) -> usize {
        self.mirrors + m
    }

    /// Mirror drawable of planar surface `m` in the background colour.
    pub fn window(&self, m: usize) -> usize {
        2 * self.mirrors + m
    }

    /// Mirror drawable of the virtual-vertex surface, if uploaded.
    pub fn curved_surface(&self) -> Option<usize> {
        self.curved_surface.then_some(3 * self.mirrors)
    }

    /// Number of object drawables.
    pub fn object_count(&self) -> usize {
        self.objects + self.ray_cast + self.refined + self.lods
    }

    /// Number of mirror drawables.
    pub fn mirror_count(&self) -> usize {
        3 * self.mirrors + usize::from(self.curved_surface)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_drawable_has_one_slot() {
        // 3 objects, 2 ray-cast covers, 4 refined, 2 levels of detail; 2
        // mirrors and the surface: objects 0..3, covers 3..5, refined 5..9,
        // levels of detail 9 10; mirrors 0 1, black 2 3, windows 4 5,
        // surface 6.
        let l = DrawableLayout {
            objects: 3,
            ray_cast: 2,
            refined: 4,
            lods: 2,
            mirrors: 2,
            portals: 0,
            curved_surface: true,
        };
        let mut objects: Vec<usize> = (0..3).map(|k| l.object(k)).collect();
        objects.extend((0..2).map(|k| l.ray_cast(k)));
        objects.extend(l.refined());
        objects.extend((0..2).map(|j| l.lod(j)));
        assert_eq!(objects, (0..11).collect::<Vec<_>>());
        assert_eq!(l.object_count(), 11);
        let mut mirrors: Vec<usize> = (0..2).map(|m| l.mirror(m)).collect();
        mirrors.extend((0..2).map(|m| l.black(m)));
        mirrors.extend((0..2).map(|m| l.window(m)));
        mirrors.extend(l.curved_surface());
        assert_eq!(mirrors, (0..7).collect::<Vec<_>>());
        assert_eq!(l.mirror_count(), 7);
        assert_eq!(
            DrawableLayout {
                curved_surface: false,
                ..l
            }
            .curved_surface(),
            None
        );
    }

    #[test]
    fn portals_follow_the_mirrors() {
        // 2 mirrors and 3 portals: surfaces 0 1 are the mirrors, 2 3 4 the
        // portals; their black drawables start at 5.
        let l = DrawableLayout {
            mirrors: 5,
            portals: 3,
            ..DrawableLayout::default()
        };
        assert_eq!(l.surface(Surface::Mirror(1)), 1);
        assert_eq!(l.surface(Surface::Portal(0)), 2);
        assert_eq!(l.surface(Surface::Portal(2)), 4);
        assert_eq!(l.black(l.surface(Surface::Portal(0))), 7);
        assert_eq!(l.mirror_count(), 15);
    }
}
