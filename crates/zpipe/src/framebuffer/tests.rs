use super::*;

#[test]
fn tiles_partition_the_image() {
    let mut fb = Framebuffer::with_tile_size(100, 70, 32).unwrap();
    let mut seen = vec![0u8; 100 * 70];
    for tile in fb.tiles_mut().collect::<Vec<_>>() {
        for y in tile.rect.y0..tile.rect.y1 {
            for x in tile.rect.x0..tile.rect.x1 {
                seen[(y * 100 + x) as usize] += 1;
            }
        }
    }
    assert!(seen.iter().all(|&n| n == 1));
}

#[test]
fn tile_offsets_address_the_same_pixels_as_the_image() {
    let mut fb = Framebuffer::with_tile_size(40, 20, 16).unwrap();
    fb.tiles_mut().for_each(|tile| {
        for y in tile.rect.y0..tile.rect.y1 {
            for x in tile.rect.x0..tile.rect.x1 {
                let i = tile.offset(x, y);
                tile.color[i] = Vec3::new(x as f32, y as f32, 0.0);
            }
        }
    });
    assert_eq!(fb.color(37, 19), Vec3::new(37.0, 19.0, 0.0));
    assert_eq!(fb.color(0, 0), Vec3::ZERO);
}

#[test]
fn sizes_outside_the_limits_are_refused() {
    assert!(matches!(Framebuffer::new(0, 5), Err(Error::ImageSize { .. })));
    assert!(matches!(Framebuffer::new(5, MAX_IMAGE_SIZE + 1), Err(Error::ImageSize { .. })));
    assert!(matches!(Framebuffer::with_tile_size(5, 5, 48), Err(Error::TileSize(48))));
}

#[test]
fn tile_samples_address_the_same_samples_as_the_image() {
    // Colour is stored plane by plane and depth sample by sample: both must find the sample
    // a tile wrote, on every tile of a padded 4× framebuffer.
    let mut fb = Framebuffer::multisampled(40, 20, 16, 4).unwrap();
    fb.tiles_mut().for_each(|mut tile| {
        tile.clear(crate::state::Clear::BLACK);
        for y in tile.rect.y0..tile.rect.y1 {
            for x in tile.rect.x0..tile.rect.x1 {
                for s in 0..4 {
                    let value = (x * 100 + y) as f32 + s as f32 / 4.0;
                    let sample = tile.sample_mut(x, y, s);
                    (*sample.color, *sample.depth, *sample.visibility) = (Vec3::splat(value), -value, s as u32);
                }
            }
        }
    });
    for (x, y, s) in [(0, 0, 0), (37, 19, 3), (16, 5, 1), (15, 16, 2)] {
        let value = (x * 100 + y) as f32 + s as f32 / 4.0;
        assert_eq!(fb.sample_color(x, y, s as usize), Vec3::splat(value), "({x}, {y}) sample {s}");
        assert_eq!(fb.sample_depth(x, y, s as usize), -value, "({x}, {y}) sample {s}");
    }
}
