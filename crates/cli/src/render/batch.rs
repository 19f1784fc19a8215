//! Rendering the jobs of one `ashlight render` in turn: each image, its `--meta` JSON and
//! its `--graph`.

use super::{extension, ms_since, options, output_path, Job, RenderArgs};
use crate::failure::{self, Failure};
use ashlight::{camera_meta, Readback, RenderOptions, RenderOutput, RenderScene, Renderer};
use ashlight_device::AdapterInfo;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What every job of one `ashlight render` shares.
pub(super) struct Batch<'a> {
    pub(super) args: &'a RenderArgs,
    /// When the command started.
    pub(super) started: Instant,
    pub(super) adapter: AdapterInfo,
    pub(super) job_count: usize,
    /// `-o -`: PNG on stdout.
    pub(super) to_stdout: bool,
}

/// One rendered frame, for its metadata.
struct Frame<'a> {
    job: &'a Job,
    path: &'a Path,
    scene: &'a RenderScene,
    options: &'a RenderOptions,
    out: &'a RenderOutput,
    render_ms: f64,
}

impl Batch<'_> {
    /// Renders job `n` (its `scene` loaded) and writes its image, metadata and graph;
    /// returns the image's path and the render time in milliseconds.
    pub(super) fn render_job(
        &self,
        renderer: &mut Renderer,
        job: &Job,
        n: usize,
        scene: &RenderScene,
    ) -> Result<(PathBuf, f64), Failure> {
        let args = self.args;
        let options = options(args, scene);
        let path = output_path(&args.output, &scene.name, n);
        let ext = self.output_extension(&path)?;
        let render_start = Instant::now();
        let readback = match ext.as_str() {
            "exr" => Readback::Hdr,
            _ if args.png16 => Readback::Ldr16,
            _ => Readback::Ldr8,
        };
        let out = renderer.render(scene, &options, readback)?;
        let render_ms = ms_since(render_start);
        self.write_image(&out, &path, &ext)?;
        if let Some(meta) = &args.meta {
            let frame = Frame {
                job,
                path: &path,
                scene,
                options: &options,
                out: &out,
                render_ms,
            };
            self.write_meta(meta, n, &frame)?;
        }
        if let Some(graph) = &args.graph {
            let graph_path = self.numbered(graph, n, "dot");
            let text = out.frame_graph.as_bytes();
            ashlight::write_atomically(&graph_path, |f| f.write_all(text))?;
        }
        Ok((path, render_ms))
    }

    /// The output format of `path` (`png` on stdout); fails unless it is PNG or EXR.
    fn output_extension(&self, path: &Path) -> Result<String, Failure> {
        let ext = if self.to_stdout {
            "png".to_owned()
        } else {
            extension(path)
        };
        if ext != "png" && ext != "exr" {
            return Err(Failure::new(
                failure::USAGE,
                format!("{}: the output must end in .png or .exr", path.display()),
            ));
        }
        Ok(ext)
    }

    /// Writes the image: PNG to stdout, or an `ext` (EXR or PNG) file at `path`.
    fn write_image(&self, out: &RenderOutput, path: &Path, ext: &str) -> Result<(), Failure> {
        let write_start = Instant::now();
        if self.to_stdout {
            let bytes = out.encode_png()?;
            std::io::stdout()
                .write_all(&bytes)
                .map_err(|e| Failure::new(failure::OTHER, format!("writing to stdout: {e}")))?;
        } else if ext == "exr" {
            out.write_exr(path, self.args.exr_float)?;
        } else {
            out.write_png(path)?;
        }
        tracing::debug!("image written in {:.1} ms", ms_since(write_start));
        Ok(())
    }

    /// `path` itself for one job; for several, its sibling numbered `n` with extension `ext`.
    fn numbered(&self, path: &Path, n: usize, ext: &str) -> PathBuf {
        if self.job_count > 1 {
            ashlight::sibling(path, &n.to_string(), ext)
        } else {
            path.to_owned()
        }
    }

    /// Writes the `--meta` JSON of job `n`'s frame.
    fn write_meta(&self, meta: &Path, n: usize, frame: &Frame) -> Result<(), Failure> {
        let json = self.meta_json(frame);
        let meta_path = self.numbered(meta, n, "json");
        let text = serde_json::to_string_pretty(&json).unwrap_or_default();
        ashlight::write_atomically(&meta_path, |f| f.write_all(text.as_bytes()))?;
        Ok(())
    }

    /// The `--meta` JSON of a frame: input, output, device, options, camera and timings.
    fn meta_json(&self, frame: &Frame) -> serde_json::Value {
        let Frame {
            job,
            path,
            scene,
            options,
            out,
            render_ms,
        } = *frame;
        let adapter = &self.adapter;
        let to_stdout = self.to_stdout;
        serde_json::json!({
            "ashlight_version": env!("CARGO_PKG_VERSION"),
            "input": match job { Job::File(p) => p.display().to_string(), Job::Builtin(b) => format!("builtin:{b}") },
            "output": if to_stdout { "-".to_owned() } else { path.display().to_string() },
            "device": { "name": adapter.name, "driver": adapter.driver_name, "driver_info": adapter.driver_info, "api_version": adapter.api_version_string() },
            "options": format!("{options:?}"),
            "settings": format!("{:?}", ashlight::effective_settings(scene, options)),
            "size": [out.width, out.height],
            "camera": camera_meta(&out.camera),
            "timings_ms": {
                "total_since_start": self.started.elapsed().as_secs_f64() * 1e3,
                "render": render_ms,
                "upload": out.timings.upload_ms,
                "compile_and_record": out.timings.compile_ms,
                "gpu_wait_and_readback": out.timings.gpu_wait_ms,
                "passes": out.timings.passes.iter().map(|(name, gpu, cpu)| serde_json::json!({ "name": name, "gpu": gpu, "cpu_record": cpu })).collect::<Vec<_>>(),
            },
        })
    }
}
