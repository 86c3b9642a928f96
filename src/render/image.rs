//! Images: RGB in `[0, 1]`, written as PNG or uncompressed 24-bit TGA by
//! the file's extension; and the diff of two renders.

use std::path::Path;
use thiserror::Error;

/// An RGB image, row 0 at the top.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` colours, row by row, each channel nominally in `[0, 1]`.
    pub pixels: Vec<[f32; 3]>,
}

/// An image file format, chosen by the file's extension in any case
/// (`.png`, `.PNG`, `.tga`, ...).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// PNG, 8-bit RGB.
    Png,
    /// Uncompressed 24-bit TGA.
    Tga,
}

impl Format {
    /// The format `path`'s extension names, if any.
    ///
    /// ```
    /// use rayproof::render::image::Format;
    /// assert_eq!(Format::of("out.PNG".as_ref()), Some(Format::Png));
    /// assert_eq!(Format::of("out.jpg".as_ref()), None);
    /// ```
    pub fn of(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?;
        if ext.eq_ignore_ascii_case("png") {
            Some(Format::Png)
        } else if ext.eq_ignore_ascii_case("tga") {
            Some(Format::Tga)
        } else {
            None
        }
    }

    /// Whether the format can hold a `width × height` image: TGA stores
    /// each side in 16 bits; PNG's 2³¹ − 1 is beyond any size the renderer
    /// accepts.
    pub(crate) fn fits(self, width: u32, height: u32) -> bool {
        match self {
            Format::Png => true,
            Format::Tga => width <= u32::from(u16::MAX) && height <= u32::from(u16::MAX),
        }
    }
}

/// Why an image could not be written.
#[derive(Debug, Error)]
pub enum ImageError {
    /// The extension is neither `.png` nor `.tga` (in any case).
    #[error("{path}: the output format is chosen by extension: .png or .tga")]
    Format {
        /// The file.
        path: String,
    },
    /// Writing failed.
    #[error("{path}: {message}")]
    Write {
        /// The file.
        path: String,
        /// What failed.
        message: String,
    },
}

impl Image {
    /// 8-bit RGB bytes: each channel clamped to `[0, 1]`, times 255, rounded.
    pub fn to_rgb8(&self) -> Vec<u8> {
        self.pixels
            .iter()
            .flat_map(|p| p.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8))
            .collect()
    }

    /// PNG bytes.
    pub(crate) fn png_bytes(&self) -> Result<Vec<u8>, String> {
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, self.width, self.height);
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            let mut w = enc.write_header().map_err(|e| e.to_string())?;
            w.write_image_data(&self.to_rgb8())
                .map_err(|e| e.to_string())?;
        }
        Ok(out)
    }

    /// Uncompressed 24-bit TGA bytes (type 2, top-left origin, BGR).
    pub(crate) fn tga_bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(18 + self.pixels.len() * 3);
        let (w, h) = (self.width as u16, self.height as u16);
        out.extend_from_slice(&[0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0]);
        out.extend_from_slice(&w.to_le_bytes());
        out.extend_from_slice(&h.to_le_bytes());
        out.extend_from_slice(&[24, 0x20]);
        for rgb in self.to_rgb8().chunks_exact(3) {
            out.extend_from_slice(&[rgb[2], rgb[1], rgb[0]]);
        }
        out
    }

    /// Writes PNG or TGA, by extension ([`Format::of`]).
    pub fn write(&self, path: &Path) -> Result<(), ImageError> {
        let name = path.display().to_string();
        let bytes = match Format::of(path) {
            Some(Format::Png) => self.png_bytes().map_err(|message| ImageError::Write {
                path: name.clone(),
                message,
            })?,
            Some(Format::Tga) => {
                if !Format::Tga.fits(self.width, self.height) {
                    return Err(ImageError::Write {
                        path: name,
                        message: "TGA images are at most 65535 pixels wide and high".into(),
                    });
                }
                self.tga_bytes()
            }
            None => return Err(ImageError::Format { path: name }),
        };
        crate::files::write_atomic(path, |w| w.write_all(&bytes)).map_err(|e| ImageError::Write {
            path: name,
            message: e.to_string(),
        })
    }

    /// An FNV-1a hash of the 8-bit pixels, for snapshots.
    pub fn hash(&self) -> String {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in self.to_rgb8() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        format!("{h:016x}")
    }

    /// A coarse text picture: each `cell × cell` block's mean luminance as
    /// one of ` .:-=+*#%@` (dark to bright), one line per block row.
    pub fn ascii(&self, cell: u32) -> Vec<String> {
        const RAMP: &[u8] = b" .:-=+*#%@";
        let cell = cell.max(1);
        (0..self.height.div_ceil(cell))
            .map(|by| {
                (0..self.width.div_ceil(cell))
                    .map(|bx| {
                        let (mut sum, mut n) = (0.0f32, 0u32);
                        for y in by * cell..((by + 1) * cell).min(self.height) {
                            for x in bx * cell..((bx + 1) * cell).min(self.width) {
                                let [r, g, b] = self.pixels[(y * self.width + x) as usize]
                                    .map(|c| c.clamp(0.0, 1.0));
                                sum += 0.299 * r + 0.587 * g + 0.114 * b;
                                n += 1;
                            }
                        }
                        let l = sum / n.max(1) as f32;
                        RAMP[((l * (RAMP.len() - 1) as f32).round() as usize).min(RAMP.len() - 1)]
                            as char
                    })
                    .collect()
            })
            .collect()
    }
}

/// How two renders' camera rays differ, pixel by pixel.
#[derive(Debug, Clone, PartialEq, Eq, Default, serde::Serialize)]
pub struct DiffCounts {
    /// Pixels whose hit object or hit/miss differs: the sum of the three below.
    pub differ: u64,
    /// The first render misses where the second hits (holes, when the first is f32).
    pub holes: u64,
    /// The first render hits where the second misses.
    pub spurious: u64,
    /// Both hit, different objects.
    pub other_object: u64,
}

/// Diff colours: hole red, spurious hit blue, other object yellow; agreeing
/// pixels dark grey where hit, black where missed.
pub const HOLE: [f32; 3] = [1.0, 0.0, 0.0];
/// See [`HOLE`].
pub const SPURIOUS: [f32; 3] = [0.0, 0.4, 1.0];
/// See [`HOLE`].
pub const OTHER_OBJECT: [f32; 3] = [1.0, 0.85, 0.0];

/// Compares the per-pixel closest-hit primitives of two renders of the same
/// size (`a` is usually f32, `b` exact).
pub fn diff(width: u32, height: u32, a: &[Option<u32>], b: &[Option<u32>]) -> (Image, DiffCounts) {
    let mut counts = DiffCounts::default();
    let pixels = a
        .iter()
        .zip(b)
        .map(|(x, y)| match (x, y) {
            (None, Some(_)) => {
                counts.holes += 1;
                HOLE
            }
            (Some(_), None) => {
                counts.spurious += 1;
                SPURIOUS
            }
            (Some(p), Some(q)) if p != q => {
                counts.other_object += 1;
                OTHER_OBJECT
            }
            (Some(_), Some(_)) => [0.25; 3],
            (None, None) => [0.0; 3],
        })
        .collect();
    counts.differ = counts.holes + counts.spurious + counts.other_object;
    (
        Image {
            width,
            height,
            pixels,
        },
        counts,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tga_has_the_24_bit_header_and_bgr_pixels() {
        let img = Image {
            width: 2,
            height: 1,
            pixels: vec![[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
        };
        let t = img.tga_bytes();
        assert_eq!(t.len(), 18 + 6);
        assert_eq!(&t[12..18], &[2, 0, 1, 0, 24, 0x20]);
        assert_eq!(&t[18..], &[0, 0, 255, 255, 0, 0]);
    }

    #[test]
    fn diff_counts_each_kind_of_difference_once() {
        let a = [None, Some(1), Some(1), Some(2), None];
        let b = [Some(0), None, Some(3), Some(2), None];
        let (img, c) = diff(5, 1, &a, &b);
        assert_eq!(
            (c.holes, c.spurious, c.other_object, c.differ),
            (1, 1, 1, 3)
        );
        assert_eq!(img.pixels[0], HOLE);
    }
}
