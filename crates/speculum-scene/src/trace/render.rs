//! The tracer's image: each pixel's grid of primary rays, and at a pixel
//! whose ray meets a glossy mirror the mean of its drawn paths (see
//! "Glossy mirrors" in the module docs of [`super`]), row by row on all
//! cores or on the calling thread.

use std::sync::atomic::{AtomicU32, Ordering};

use rayon::prelude::*;

use super::glossy::Scatter;
use super::sampler::PathSampler;
use super::{MAX_ROUGH_SAMPLES, MAX_SAMPLES, TraceOptions, Tracer};
use crate::glam::{DVec3, Vec3};
use crate::image::LinearImage;

impl Tracer<'_> {
    /// The colour of a primary ray through `(x, y)`, without recording the
    /// path: the ray's colour, or where it meets a glossy mirror the mean of
    /// `paths` paths drawn for sub-pixel sample `sub` of pixel `pixel`.
    fn sample(&self, x: f64, y: f64, pixel: (u32, u32, u32), paths: u32, seed: u64) -> Vec3 {
        let dir = self.primary_dir(x, y);
        let mut axis = Scatter::Axis { met: false };
        let color = self.trace_from(self.eye, dir, true, None, &mut axis).0;
        if matches!(axis, Scatter::Axis { met: false }) {
            return color;
        }
        let (px, py, sub) = pixel;
        let mut sum = DVec3::ZERO;
        for i in 0..paths {
            let sampler = PathSampler::new(seed, px, py, sub, i, paths);
            let mut scatter = Scatter::Sampled(sampler);
            sum += self
                .trace_from(self.eye, dir, true, None, &mut scatter)
                .0
                .as_dvec3();
        }
        (sum / f64::from(paths)).as_vec3()
    }

    /// Renders the scene's camera image.
    pub fn render(&self, options: &TraceOptions) -> LinearImage {
        self.render_with_progress(options, &|_, _| {})
    }

    /// Renders the image, calling `progress(rows_done, rows_total)` each time a
    /// row is finished (from worker threads when `parallel`).
    pub fn render_with_progress(
        &self,
        options: &TraceOptions,
        progress: &(dyn Fn(u32, u32) + Sync),
    ) -> LinearImage {
        let cam = &self.scene.camera;
        let (w, h) = (cam.width, cam.height);
        let n = options.samples.clamp(1, MAX_SAMPLES);
        let inv = 1.0 / f64::from(n);
        let norm = 1.0 / (n * n) as f32;
        let paths = options
            .rough_samples
            .clamp(1, MAX_ROUGH_SAMPLES)
            .div_ceil(n * n);
        let done = AtomicU32::new(0);
        let mut pixels = vec![Vec3::ZERO; w as usize * h as usize];
        let do_row = |y: usize, row: &mut [Vec3]| {
            for (x, out) in row.iter_mut().enumerate() {
                let mut sum = Vec3::ZERO;
                for j in 0..n {
                    for i in 0..n {
                        let sx = x as f64 + (f64::from(i) + 0.5) * inv;
                        let sy = y as f64 + (f64::from(j) + 0.5) * inv;
                        let pixel = (x as u32, y as u32, j * n + i);
                        sum += self.sample(sx, sy, pixel, paths, options.seed);
                    }
                }
                *out = sum * norm;
            }
            let finished = done.fetch_add(1, Ordering::Relaxed) + 1;
            progress(finished, h);
        };
        if w > 0 {
            if options.parallel {
                pixels
                    .par_chunks_mut(w as usize)
                    .enumerate()
                    .for_each(|(y, row)| do_row(y, row));
            } else {
                pixels
                    .chunks_mut(w as usize)
                    .enumerate()
                    .for_each(|(y, row)| do_row(y, row));
            }
        }
        LinearImage::from_pixels(w, h, pixels).unwrap_or_else(|| LinearImage::new(w, h))
    }
}
