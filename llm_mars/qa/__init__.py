"""Question answering about recorded matches.

context.py   the QA context: a pure fold over a match's records (QAContextBuilder, build_context)
facts.py     the context's facts and their compact XML text (QAContext.to_xml / from_xml)
questions.py question kinds and the keyword parser (parse_question -> Query)
grader.py    the true answer per kind (truth) and the automatic grader (grade)
reference.py the deterministic reference answerer (answer_from_facts)
answering.py an answerer's reading of a question and its answer over a context (asking a log: app/ask.py)
chat.py      route(utterance) and the dialogue loop chat(input_lines, session)
conventions.py / vocab.py  how the sim names things; how facts are said and found in text
"""
