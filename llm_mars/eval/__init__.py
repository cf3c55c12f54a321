"""Task integration accuracy: benchmark format, structural and execution graders, runner, report.

- ``bench_format.load_bench(path) -> list[BenchItem]``
- ``structural.grade_structural(item, trees) -> list[TaskGrade]`` (static, on the XML)
- ``execution.ExecutionGrader`` (a Consumer) / ``grade_execution(item, records) -> list[TaskGrade]``
- ``runner.evaluate(bench, out_dir, trees_dir=|generator=, simulate=)``, ``runner.regrade_logs(logs, bench)``
- ``report.summarize / write_report`` (summary.json, report.md, accuracy.png)

What the execution grader assumes about the simulator's events is all in ``conventions``.
"""
