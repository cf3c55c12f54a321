"""The application layer: the I/O over the pure layers.

qa/ and eval/ are folds over a match's events; here they meet files and processes: a question asked of
a log file, the child that reads it ahead, the evaluations that play matches, and their report files.

ask.py           ask(log_path, question, ...) -> AskResult: a question answered from a log
read_ahead.py    the shipped qa model reading the question in a forked child while the log is read
qa_eval.py       QA accuracy on held-out phrasings: evaluate_qa over logs, its report, its matches' logs
qa_blind_eval.py the blind QA evaluation's matches and report (the grading is eval/qa_blind.py's)
eval_runner.py   a benchmark run: trees, a match per command, grades (evaluate, regrade_logs)
eval_report.py   a benchmark run's summary.json, report.md and accuracy.png
eval_files.py    the files eval's folds read: benchmarks, blind questions, a log's records for the truth
"""
