"""Task integration accuracy: benchmark format, structural and execution graders, the summary.

- ``bench_format.parse_bench(text, source) -> list[BenchItem]`` (the file is read by app/eval_files.py)
- ``structural.grade_structural(item, trees) -> list[TaskGrade]`` (static, on the XML)
- ``execution.ExecutionGrader`` (a Consumer) / ``grade_execution(item, records) -> list[TaskGrade]``
- ``report.summarize(results) -> dict`` (the JSON summary)

Running a benchmark and writing its report are the application's: app/eval_runner.py, app/eval_report.py.

What the execution grader assumes about the simulator's events is all in ``conventions``.
"""
