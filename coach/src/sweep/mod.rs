//! Parallel schedule sweeps: many synthetic learners under many assist schedules, saved as they finish,
//! summarised with the papers' statistics, written out as tables and plots.

pub(crate) mod check;
pub(crate) mod config;

pub use check::{MAX_CHUNK_TRIALS, MAX_LEARNER_TRIALS, MAX_SCHEDULES};
pub use config::{ScheduleConfig, SweepConfig, DEFAULT_TOML, MAX_CONFIG_BYTES, MAX_LEARNERS};
pub mod chunk;
pub(crate) mod dataset;
pub(crate) mod execute;
pub(crate) mod outdir;
pub(crate) mod parquet;
pub(crate) mod record;
pub(crate) mod remote;
pub(crate) mod store;

pub use chunk::{ChunkId, Format};
pub use dataset::DATASET_DIR;
pub use execute::{execute, execute_in, ExecuteOptions, SweepResults};
pub use outdir::{OutDir, LOCK_FILE};
pub use record::LearnerRecord;
pub use remote::{
    chunk_ids, compute_chunk, config_from_wire, config_to_wire, ChunkStore, Finished,
};
pub use store::{Chunk, ResultsSink, ResultsWriter, RESULTS_FILE};
pub(crate) mod metrics;
pub(crate) mod reduce;
pub use metrics::{schedule_metrics, Interval, ScheduleMetrics};
pub use reduce::{Moments, ScheduleReducer};
pub(crate) mod groups;
pub(crate) mod report;
pub use report::{summarise, Ranked, Summary};
pub(crate) mod table;
pub use table::{p_text, table, TableLayout, FIT_COLUMNS};
pub(crate) mod export;
pub(crate) mod plot;
