//! lightlab: an interactive lighting editor and material playground.
//!
//! The classic lit container scene of the "Lighting II" lecture (diffuse and specular maps,
//! a directional sun, point lights with constant/linear/quadratic attenuation, a flashlight
//! with a soft edge), every parameter editable live, rendered by one wgpu renderer that also
//! serves the command line and the tests, and measured against an f64 CPU reference.
//!
//! Module map (data flows top to bottom; see `ARCHITECTURE.md`):
//! - [`scene`]: the scene as plain data, which is also the preset format (RON);
//! - [`attenuation`]: F_att, the Ogre3D table, coefficients for a range, the rated range;
//! - [`guards`]: the numeric guards shared by the WGSL and the reference;
//! - [`tone`]: the output pass's constants (middle grey, luminance, false colour's bands,
//!   AgX's and Neutral's), shared by its WGSL, the reference and the editor;
//! - [`numbers`]: numbers as a person typed them (no float noise in printed values);
//! - [`lights`]: the lights as the shaders take them (the one conversion from user units);
//! - [`raycast`]: the scene's objects and light cubes and the ray tests the reference and the
//!   editor share;
//! - [`shapes`]: the box, plane and sphere: their meshes, ray tests, normals and texture
//!   coordinates;
//! - [`models`]: models from files (OBJ, glTF): loading, limits, repairs, their ray tests;
//! - [`texels`]: decoding images with limits, sRGB, mip chains;
//! - [`reference`](mod@reference): f64 shading, ray-cast reference frames, and comparing GPU frames to them;
//! - [`render`]: the wgpu renderer, headless devices, benchmarks;
//! - [`report`]: the accuracy/cost report;
//! - [`app`]: the eframe editor;
//! - [`check`], [`fuzz`], [`atomic_write`]: `lightlab check`, the fuzzer, safe saves.

pub mod ab;
pub mod app;
pub mod atomic_write;
pub mod attenuation;
pub mod check;
pub mod export;
pub mod exr;
pub mod fuzz;
pub mod guards;
pub mod lights;
pub mod models;
pub mod numbers;
pub mod raycast;
pub mod reference;
pub mod render;
pub mod report;
pub mod scene;
pub mod shapes;
pub mod texels;
pub mod tone;
