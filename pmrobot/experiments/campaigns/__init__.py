"""Sweeps and what is read from them: sweep files (`sweepfile`), running every cell (`sweep`), statistics across runs (`runstats`) and the sweep report (`report`)."""
