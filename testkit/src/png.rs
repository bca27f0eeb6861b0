//! Decoded PNG images, to check what a plot or a browser drew.

/// An 8-bit image as RGB pixels, row by row from the top left (any alpha
/// channel dropped).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Channels of the PNG: 3 (RGB) or 4 (RGBA).
    pub channels: u8,
    /// `3 * width * height` bytes: red, green, blue.
    pub rgb: Vec<u8>,
}

impl Image {
    /// Decodes an 8-bit RGB or RGBA PNG.
    ///
    /// # Panics
    ///
    /// When `png` is not one.
    pub fn decode(png: &[u8]) -> Self {
        let mut reader = png::Decoder::new(std::io::Cursor::new(png))
            .read_info()
            .expect("a PNG header");
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).expect("a PNG frame");
        assert_eq!(info.bit_depth, png::BitDepth::Eight, "an 8-bit PNG");
        let channels: u8 = match info.color_type {
            png::ColorType::Rgb => 3,
            png::ColorType::Rgba => 4,
            other => panic!("unexpected colour type {other:?}"),
        };
        let n = info.width as usize * info.height as usize;
        let rgb = buf[..n * usize::from(channels)]
            .chunks_exact(usize::from(channels))
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect();
        Self {
            width: info.width,
            height: info.height,
            channels,
            rgb,
        }
    }

    /// The pixels, row by row.
    pub fn pixels(&self) -> impl Iterator<Item = [u8; 3]> + '_ {
        self.rgb.chunks_exact(3).map(|p| [p[0], p[1], p[2]])
    }

    /// The pixel in column `x`, row `y` (panics outside the image).
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        assert!(
            x < self.width && y < self.height,
            "pixel ({x}, {y}) outside"
        );
        let i = (y as usize * self.width as usize + x as usize) * 3;
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// The fraction of pixels with some channel below `white` (not blank),
    /// and the number of distinct colours.
    pub fn ink(&self, white: u8) -> (f64, usize) {
        let mut colours = std::collections::HashSet::new();
        let mut inked = 0usize;
        for p in self.pixels() {
            colours.insert(p);
            if p.iter().any(|&c| c < white) {
                inked += 1;
            }
        }
        let n = (self.width as usize * self.height as usize).max(1);
        (inked as f64 / n as f64, colours.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn encode(width: u32, height: u32, colour: png::ColorType, data: &[u8]) -> Vec<u8> {
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, width, height);
            enc.set_color(colour);
            enc.set_depth(png::BitDepth::Eight);
            enc.write_header().unwrap().write_image_data(data).unwrap();
        }
        out
    }

    #[test]
    fn images_decode_to_rgb_with_alpha_dropped() {
        let rgba = [10, 20, 30, 255, 40, 50, 60, 0, 70, 80, 90, 128];
        let img = Image::decode(&encode(3, 1, png::ColorType::Rgba, &rgba));
        assert_eq!((img.width, img.height, img.channels), (3, 1, 4));
        assert_eq!(
            img.pixels().collect::<Vec<_>>(),
            vec![[10, 20, 30], [40, 50, 60], [70, 80, 90]]
        );
        assert_eq!(img.pixel(2, 0), [70, 80, 90]);
        let rgb = [1, 2, 3, 250, 250, 250];
        let img = Image::decode(&encode(1, 2, png::ColorType::Rgb, &rgb));
        assert_eq!((img.width, img.height, img.channels), (1, 2, 3));
        assert_eq!(img.rgb, rgb.to_vec());
        assert_eq!(img.pixel(0, 1), [250, 250, 250]);
        let (ink, colours) = img.ink(245);
        assert!((ink - 0.5).abs() < 1e-12 && colours == 2, "{ink} {colours}");
    }
}
