"""Whole jobs timed as whole processes (docs/jobs.md): run.py measures, inputs.py writes the files,
stages.py times one job by stage, mipmap_choice.py the mipmap measurement, report.py the page, scripts/ the
floor and pyrender jobs."""
