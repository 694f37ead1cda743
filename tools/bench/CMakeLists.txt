# Google Benchmark programs (Release builds): one file per module.
