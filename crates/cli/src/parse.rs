//! Parsers for option values: `WxH`, `X,Y,Z`, `R,G,B[,A]`, lists.

/// `WxH`, e.g. `256x256`.
pub fn size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("{s:?} is not WIDTHxHEIGHT"))?;
    let parse = |t: &str| {
        t.trim()
            .parse::<u32>()
            .map_err(|_| format!("{s:?} is not WIDTHxHEIGHT"))
    };
    let (w, h) = (parse(w)?, parse(h)?);
    if w == 0 || h == 0 {
        return Err(format!("{s:?}: width and height must be positive"));
    }
    Ok((w, h))
}

fn floats(s: &str, n: std::ops::RangeInclusive<usize>) -> Result<Vec<f32>, String> {
    let v: Vec<f32> = s
        .split(',')
        .map(|t| {
            t.trim()
                .parse::<f32>()
                .map_err(|_| format!("{t:?} in {s:?} is not a number"))
        })
        .collect::<Result<_, _>>()?;
    if !n.contains(&v.len()) || v.iter().any(|x| !x.is_finite()) {
        return Err(format!(
            "{s:?} needs {} to {} finite numbers",
            n.start(),
            n.end()
        ));
    }
    Ok(v)
}

/// `X,Y,Z`.
pub fn vec3(s: &str) -> Result<glam::Vec3, String> {
    let v = floats(s, 3..=3)?;
    Ok(glam::Vec3::new(v[0], v[1], v[2]))
}

/// `R,G,B` or `R,G,B,A` (linear, alpha defaults to 1).
pub fn rgba(s: &str) -> Result<[f32; 4], String> {
    let v = floats(s, 3..=4)?;
    Ok([v[0], v[1], v[2], v.get(3).copied().unwrap_or(1.0)])
}

/// A finite number (seconds, …).
pub fn finite_f32(s: &str) -> Result<f32, String> {
    floats(s, 1..=1).map(|v| v[0])
}

/// A positive finite number (frames per second, …).
pub fn positive_f32(s: &str) -> Result<f32, String> {
    let v = finite_f32(s)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(format!("{s:?} must be positive"))
    }
}

/// Frames `first` to `last` (both included), every `step`-th: `--frames A-B[:STEP]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FrameRange {
    /// The first frame.
    pub first: u32,
    /// The last frame (no smaller than `first`).
    pub last: u32,
    /// Frames from one to the next (at least 1).
    pub step: u32,
}

impl FrameRange {
    /// The frame numbers in order.
    pub fn frames(&self) -> impl Iterator<Item = u32> {
        (self.first..=self.last).step_by(self.step as usize)
    }
}

/// `A-B` or `A-B:STEP` (or a single frame `A`).
pub fn frames(s: &str) -> Result<FrameRange, String> {
    let bad = || format!("{s:?} is not FIRST-LAST[:STEP] (frame numbers, e.g. 0-59 or 0-120:2)");
    let (range, step) = s.split_once(':').unwrap_or((s, "1"));
    let number = |t: &str| t.trim().parse::<u32>().map_err(|_| bad());
    let (first, last) = match range.split_once('-') {
        Some((a, b)) => (number(a)?, number(b)?),
        None => (number(range)?, number(range)?),
    };
    let step = number(step)?;
    if last < first || step == 0 {
        return Err(bad());
    }
    Ok(FrameRange { first, last, step })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_parse_and_bad_ones_are_explained() {
        assert_eq!(size("256x128"), Ok((256, 128)));
        assert!(size("256").is_err() && size("0x5").is_err() && size("ax5").is_err());
        assert_eq!(vec3("1, 2,3").unwrap(), glam::Vec3::new(1.0, 2.0, 3.0));
        assert!(vec3("1,2").is_err() && vec3("1,2,nan").is_err());
        assert_eq!(finite_f32("1.5"), Ok(1.5));
        assert!(finite_f32("inf").is_err() && finite_f32("1,2").is_err());
        assert!(positive_f32("0").is_err() && positive_f32("24").is_ok());
        let r = frames("2-10:4").unwrap();
        assert_eq!(r.frames().collect::<Vec<_>>(), vec![2, 6, 10]);
        assert_eq!(frames("7").unwrap().frames().collect::<Vec<_>>(), vec![7]);
        assert!(frames("5-2").is_err() && frames("0-9:0").is_err() && frames("a-b").is_err());
        assert_eq!(rgba("0.1,0.2,0.3").unwrap(), [0.1, 0.2, 0.3, 1.0]);
        assert_eq!(rgba("0,0,0,0").unwrap(), [0.0; 4]);
    }
}
