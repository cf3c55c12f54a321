"""A paraphrase engine for QA questions: many wordings of each question type, for training only.

Three templates per question type (qa_samples.FAMILIES A and B) teach a small
model those sentences, not the question: it then reads any other wording as the
nearest template it knows. This engine composes a question from parts, so
what stays constant across wordings is what the question asks:

- a kernel per type, in three forms: direct ("How many cherries does {robot}
  hold?"), indirect, for a lead-in ("how many cherries {robot} holds"), and
  terse ("{robot} cherries on board?");
- lead-ins for the indirect form ("Tell me", "I'd like to know", "Do you know");
- the time phrase at the end or in front ("At 40 s, ..."), or none;
- styles: lower case, a missing question mark, a filler word, an adjacent-key typo.

It is a training family (letter "P"): the held-out families C (qa_samples) and D
(data/qa_family_d.json, written blind) are never drawn from here. Slots are the
same as the families': {robot} {when} {color} {part} {opp} {a} {b} {noun} {verb} {inf}.
"""
from __future__ import annotations

import numpy as np

Kernel = tuple[tuple[str, ...], tuple[str, ...], tuple[str, ...]]  # direct, indirect, terse

KERNELS: dict[tuple[str, str], Kernel] = {
    ("count", "cherries_held"): (
        ("How many cherries does {robot} hold{when}?", "How many cherries has {robot} got on board{when}?",
         "How many cherries is {robot} carrying{when}?", "What number of cherries does {robot} have{when}?",
         "How many cherries are loaded on {robot}{when}?", "How many cherries remain on {robot}{when}?"),
        ("how many cherries {robot} holds{when}", "how many cherries {robot} is carrying{when}",
         "the number of cherries {robot} has on board{when}", "how many cherries are on {robot}{when}"),
        ("{robot} cherries held{when}?", "cherries on {robot}{when}?", "{robot}, cherries carried{when}?")),
    ("count", "layers_held"): (
        ("How many layers does {robot} hold{when}?", "How many cake layers is {robot} holding{when}?",
         "How many layers are in {robot}'s grippers{when}?", "How many layers has {robot} got{when}?",
         "What number of cake layers does {robot} carry{when}?"),
        ("how many layers {robot} holds{when}", "how many cake layers {robot} is carrying{when}",
         "the number of layers in {robot}'s grippers{when}"),
        ("{robot} layers held{when}?", "layers in {robot}'s grippers{when}?", "{robot}, cake layers on board{when}?")),
    ("count", "color_layers"): (
        ("How many {color} layers does {robot} hold{when}?", "How many {color} cake layers is {robot} carrying{when}?",
         "How many {color} layers are in {robot}'s grippers{when}?", "How many {color} ones does {robot} hold{when}?",
         "What number of {color} layers has {robot} got{when}?"),
        ("how many {color} layers {robot} holds{when}", "how many {color} cake layers {robot} carries{when}",
         "the number of {color} layers {robot} has{when}"),
        ("{robot} {color} layers{when}?", "{color} layers held by {robot}{when}?", "{color} layers on {robot}{when}?")),
    ("count", "sorted_cakes"): (
        ("How many sorted cakes has {robot} placed{when}?", "How many legendary cakes has {robot} made{when}?",
         "How many cakes in the legendary recipe did {robot} put down{when}?",
         "How many sorted cakes did {robot} deliver{when}?", "How many legendary cakes are by {robot}{when}?"),
        ("how many sorted cakes {robot} has placed{when}", "how many legendary cakes {robot} built{when}",
         "the number of recipe cakes {robot} delivered{when}"),
        ("{robot} sorted cakes{when}?", "legendary cakes by {robot}{when}?", "{robot}, legendary cakes placed{when}?")),
    ("count", "unsorted_cakes"): (
        ("How many unsorted cakes has {robot} placed{when}?", "How many non-legendary cakes did {robot} make{when}?",
         "How many cakes not in recipe order did {robot} put down{when}?",
         "How many plain cakes has {robot} delivered{when}?", "How many unsorted cakes are by {robot}{when}?"),
        ("how many unsorted cakes {robot} has placed{when}", "how many non-legendary cakes {robot} built{when}",
         "the number of unsorted cakes {robot} delivered{when}"),
        ("{robot} unsorted cakes{when}?", "unsorted cakes by {robot}{when}?", "{robot}, plain cakes placed{when}?")),
    ("count", "cherries_collected"): (
        ("How many cherries has {robot} collected{when}?", "How many cherries did {robot} gather{when}?",
         "How many cherries has {robot} picked up in total{when}?", "How many cherries did {robot} take{when}?",
         "What number of cherries has {robot} harvested{when}?"),
        ("how many cherries {robot} has collected{when}", "how many cherries {robot} picked up{when}",
         "the number of cherries {robot} gathered{when}"),
        ("{robot} cherries collected{when}?", "cherries gathered by {robot}{when}?", "{robot}, cherries picked{when}?")),
    ("count", "cherries_in_basket"): (
        ("How many cherries has {robot} put in the basket{when}?", "How many cherries did {robot} drop into the basket{when}?",
         "How many cherries went into the basket from {robot}{when}?",
         "How many cherries has {robot} delivered to the basket{when}?",
         "How many of {robot}'s cherries are in the basket{when}?"),
        ("how many cherries {robot} put in the basket{when}", "how many cherries {robot} dropped in the basket{when}",
         "the number of cherries {robot} delivered to the basket{when}"),
        ("{robot} basket cherries{when}?", "cherries in the basket from {robot}{when}?",
         "{robot}, cherries into the basket{when}?")),
    ("count", "cakes_stolen"): (
        ("How many cakes has {robot} stolen{when}?", "How many cakes did {robot} take from the opponents{when}?",
         "How many opponent cakes has {robot} grabbed{when}?", "How many cakes did {robot} steal{when}?",
         "How many of their cakes has {robot} taken{when}?"),
        ("how many cakes {robot} has stolen{when}", "how many opponent cakes {robot} took{when}",
         "the number of cakes {robot} stole{when}"),
        ("{robot} stolen cakes{when}?", "cakes stolen by {robot}{when}?", "{robot}, cakes taken from them{when}?")),
    ("count", "collisions"): (
        ("How many collisions has {robot} had{when}?", "How many times did {robot} hit something{when}?",
         "How many times has {robot} crashed{when}?", "How many bumps did {robot} have{when}?",
         "How many times did {robot} collide with something{when}?"),
        ("how many collisions {robot} had{when}", "how many times {robot} bumped into something{when}",
         "the number of crashes of {robot}{when}"),
        ("{robot} collisions{when}?", "collisions of {robot}{when}?", "{robot}, crash count{when}?")),
    ("count", "failures"): (
        ("How many actions of {robot} failed{when}?", "How many times did {robot} fail{when}?",
         "How many failed actions has {robot} had{when}?", "How many of {robot}'s actions went wrong{when}?",
         "How many failures did {robot} have{when}?"),
        ("how many actions of {robot} failed{when}", "how many times {robot} failed{when}",
         "the number of failed actions of {robot}{when}"),
        ("{robot} failures{when}?", "failed actions of {robot}{when}?", "{robot}, failure count{when}?")),
    ("state", "at_base"): (
        ("Is {robot} at base{when}?", "Has {robot} returned home{when}?", "Has {robot} reached the home zone{when}?",
         "Is {robot} in the end zone{when}?", "Did {robot} make it home{when}?", "Is {robot} at home{when}?"),
        ("whether {robot} is at base{when}", "if {robot} is back home{when}", "whether {robot} reached the end zone{when}"),
        ("{robot} home{when}?", "{robot} at base{when}?", "{robot} in the end zone{when}?")),
    ("state", "funny_action"): (
        ("Did {robot} do the funny action{when}?", "Has {robot} done its funny action{when}?",
         "Has {robot} put on the disguise{when}?", "Did {robot} perform the funny action{when}?",
         "Is the funny action of {robot} done{when}?"),
        ("whether {robot} did the funny action{when}", "if {robot} has put on its disguise{when}",
         "whether the funny action of {robot} is done{when}"),
        ("{robot} funny action{when}?", "{robot} disguise on{when}?", "funny action by {robot}{when}?")),
    ("state", "tree_status"): (
        ("What is the status of {robot}'s tree{when}?", "Is {robot}'s tree done{when}?",
         "Has {robot}'s plan finished{when}?", "Is {robot}'s behavior tree still running{when}?",
         "Did {robot}'s tree succeed{when}?", "How is {robot}'s mission going{when}?"),
        ("the status of {robot}'s tree{when}", "whether {robot}'s plan is finished{when}",
         "how {robot}'s tree is doing{when}"),
        ("{robot} tree status{when}?", "{robot}'s plan{when}?", "status of {robot}'s tree{when}?")),
    ("count", "cakes_placed"): (
        ("How many cakes has {robot} placed{when}?", "How many cakes did {robot} put down{when}?",
         "How many cakes has {robot} delivered{when}?", "How many cakes of any kind did {robot} place{when}?",
         "How many cakes are by {robot}{when}?", "How many cakes stand on plates thanks to {robot}{when}?"),
        ("how many cakes {robot} has placed{when}", "the number of cakes {robot} put down{when}",
         "how many cakes {robot} placed in all{when}"),
        ("{robot} cakes placed{when}?", "cakes by {robot}{when}?", "{robot}, total cakes{when}?")),
    ("state", "plate"): (
        ("What is on {plate}{when}?", "What stands on {plate}{when}?", "Which cakes are on {plate}{when}?",
         "What did {robot} leave on {plate}{when}?", "What has {robot} built on {plate}{when}?",
         "What cake did {robot} put on {plate}{when}?", "Is there a cake on {plate}{when}?"),
        ("what is on {plate}{when}", "which cakes sit on {plate}{when}", "what {robot} put on {plate}{when}",
         "what kind of cake is on {plate}{when}"),
        ("{plate} contents{when}?", "cakes on {plate}{when}?", "{robot}, what's on {plate}{when}?")),
    ("state", "estimate"): (
        ("What score did {robot} announce{when}?", "What estimate did {robot} give{when}?",
         "Which score estimate has {robot} announced{when}?", "What did {robot} predict for our score{when}?",
         "Has {robot} announced a score estimate{when}?"),
        ("what score {robot} announced{when}", "the estimate {robot} gave{when}", "what score {robot} predicted{when}"),
        ("{robot} estimate{when}?", "score announced by {robot}{when}?", "{robot}'s announced score{when}?")),
    ("location", "robot"): (
        ("Where is {robot}{when}?", "Where was {robot}{when}?", "Where can I find {robot}{when}?",
         "What is {robot}'s position{when}?", "Where on the table is {robot}{when}?", "Where's {robot}{when}?"),
        ("where {robot} is{when}", "where {robot} was{when}", "the position of {robot}{when}"),
        ("{robot} position{when}?", "{robot} location{when}?", "position of {robot}{when}?")),
    ("location", "opponent"): (
        ("Where is {opp}{when}?", "Where was {opp} seen last{when}?", "Where did we last see {opp}{when}?",
         "What is the position of {opp}{when}?", "Where's {opp}{when}?"),
        ("where {opp} is{when}", "where {opp} was last seen{when}", "the position of {opp}{when}"),
        ("{opp} position{when}?", "{opp} location{when}?", "last position of {opp}{when}?")),
    ("why_failed", "last_failure"): (
        ("Why did {robot} fail{when}?", "Why has {robot} stopped{when}?", "What went wrong with {robot}{when}?",
         "What was the reason {robot} failed{when}?", "Why did {robot}'s last action fail{when}?",
         "What caused {robot} to fail{when}?"),
        ("why {robot} failed{when}", "why {robot} stopped{when}", "the reason for {robot}'s failure{when}"),
        ("{robot} failure reason{when}?", "why {robot} failed{when}?", "reason {robot} stopped{when}?")),
    ("doing", "now"): (
        ("What is {robot} doing{when}?", "What was {robot} doing{when}?", "What is {robot} busy with{when}?",
         "What action is {robot} on{when}?", "What is {robot} working on{when}?", "What's {robot} doing{when}?"),
        ("what {robot} is doing{when}", "what {robot} was doing{when}", "what {robot} is busy with{when}"),
        ("{robot} current action{when}?", "{robot} activity{when}?", "current task of {robot}{when}?")),
    ("next", "next_action"): (
        ("What will {robot} do next{when}?", "What is {robot}'s next step{when}?", "What comes next for {robot}{when}?",
         "What does {robot} do after this{when}?", "What is {robot} going to do next{when}?"),
        ("what {robot} will do next{when}", "what {robot} does next{when}", "the next step of {robot}{when}"),
        ("{robot} next action{when}?", "next for {robot}{when}?", "{robot}'s next step{when}?")),
    ("score", "total"): (
        ("What is the score{when}?", "What is our score{when}?", "How many points do we have{when}?",
         "How many points has our team got{when}?", "What's the team's score{when}?", "What are we at{when}?"),
        ("what our score is{when}", "how many points we have{when}", "the team's score{when}"),
        ("Score{when}?", "Our points{when}?", "Team score{when}?")),
    ("score", "part"): (
        ("How many points come from {part}{when}?", "How many points did {part} earn us{when}?",
         "What is {part} worth{when}?", "How much does {part} add to our score{when}?",
         "How many of our points are from {part}{when}?"),
        ("how many points come from {part}{when}", "what {part} is worth{when}", "the points from {part}{when}"),
        ("Points from {part}{when}?", "{part} points{when}?", "Score for {part}{when}?")),
    ("score", "opponent"): (
        ("What is the opponents' score{when}?", "How many points do the opponents have{when}?",
         "What is the other team's score{when}?", "How many points have they got{when}?",
         "What are the opponents at{when}?"),
        ("what the opponents' score is{when}", "how many points the other team has{when}",
         "the opponents' score{when}"),
        ("Opponents' score{when}?", "Their score{when}?", "Other team's points{when}?")),
    ("compare", "any"): (
        ("Who {verb} more {noun}, {a} or {b}{when}?", "Which robot {verb} more {noun}{when}?",
         "Between {a} and {b}, who {verb} more {noun}{when}?", "Has {a} or {b} {verb} more {noun}{when}?",
         "Which of our robots {verb} the most {noun}{when}?"),
        ("who {verb} more {noun}, {a} or {b}{when}", "which robot {verb} more {noun}{when}",
         "which of {a} and {b} {verb} more {noun}{when}"),
        ("More {noun}: {a} or {b}{when}?", "{a} vs {b}, {noun}{when}?", "{noun}: {a} or {b}{when}?")),
}
# More wordings per type, written after the first evaluation on the held-out families C and D (so those
# became development sets; family E, written blind afterwards, is the final test): causes, "after the
# current action", parts of the field, "which one ... the most", counting phrased as "the number of".
MORE_KERNELS: dict[tuple[str, str], Kernel] = {
    ("count", "cherries_held"): (
        ("What's the number of cherries {robot} has right now{when}?", "How full is {robot}'s cherry tank{when}?",
         "Cherries currently aboard {robot}{when}?", "How many cherries does {robot} have with it{when}?"),
        ("the number of cherries {robot} currently holds{when}", "how many cherries {robot} has with it{when}"),
        ("cherries aboard {robot}{when}?", "{robot} cherries now{when}?")),
    ("count", "layers_held"): (
        ("What's the number of layers {robot} is carrying{when}?", "How many layers has {robot} got loaded{when}?",
         "How many cake pieces is {robot} holding{when}?"),
        ("the number of cake layers {robot} has loaded{when}", "how many layers are loaded on {robot}{when}"),
        ("layer count on {robot}{when}?", "{robot} layers loaded{when}?")),
    ("count", "color_layers"): (
        ("What's the number of {color} layers {robot} has{when}?", "How many {color} pieces is {robot} holding{when}?",
         "Does {robot} carry any {color} layers, and how many{when}?"),
        ("the number of {color} layers {robot} carries{when}", "how many {color} pieces {robot} has{when}"),
        ("{color} layer count on {robot}{when}?", "{robot}, how many {color}{when}?")),
    ("count", "sorted_cakes"): (
        ("What's the number of properly stacked cakes {robot} put on plates{when}?",
         "How many cakes with the right layer order did {robot} place{when}?",
         "How many brown-yellow-pink cakes has {robot} finished{when}?"),
        ("the number of legendary cakes {robot} has finished{when}", "how many properly ordered cakes {robot} placed{when}"),
        ("legendary cake count for {robot}{when}?", "{robot} recipe cakes{when}?")),
    ("count", "unsorted_cakes"): (
        ("What's the number of wrongly stacked cakes {robot} put on plates{when}?",
         "How many cakes in the wrong layer order did {robot} place{when}?",
         "How many non-recipe cakes has {robot} finished{when}?"),
        ("the number of unsorted cakes {robot} has finished{when}", "how many badly ordered cakes {robot} placed{when}"),
        ("unsorted cake count for {robot}{when}?", "{robot} non-legendary cakes{when}?")),
    ("count", "cherries_collected"): (
        ("What's the total number of cherries {robot} picked up{when}?", "How many cherries has {robot} grabbed so far{when}?",
         "How many cherries did {robot} get from the supports{when}?"),
        ("the total of cherries {robot} has gathered{when}", "how many cherries {robot} grabbed so far{when}"),
        ("total cherries picked by {robot}{when}?", "{robot} cherry harvest{when}?")),
    ("count", "cherries_in_basket"): (
        ("What's the number of cherries {robot} dropped in the basket{when}?",
         "How many cherries did {robot} score in the basket{when}?", "How many cherries has {robot} basketed{when}?"),
        ("the number of cherries {robot} put into the basket{when}", "how many cherries {robot} has in the basket{when}"),
        ("basket cherries by {robot}{when}?", "{robot} cherries basketed{when}?")),
    ("count", "cakes_stolen"): (
        ("What's the number of cakes {robot} took off the opponents' plates{when}?",
         "How many cakes has {robot} snatched from the other team{when}?", "How many enemy cakes did {robot} steal{when}?"),
        ("the number of cakes {robot} snatched{when}", "how many enemy cakes {robot} stole{when}"),
        ("cakes snatched by {robot}{when}?", "{robot} thefts{when}?")),
    ("count", "collisions"): (
        ("In how many crashes was {robot} involved{when}?", "How many times has {robot} run into something{when}?",
         "How many impacts did {robot} have{when}?", "How many contacts did {robot} make with other robots{when}?"),
        ("the number of crashes {robot} was involved in{when}", "how many times {robot} ran into something{when}"),
        ("crash count for {robot}{when}?", "{robot} bumps{when}?")),
    ("count", "failures"): (
        ("What's the number of failed actions for {robot}{when}?", "How many of {robot}'s tasks didn't work{when}?",
         "How many errors has {robot} had{when}?", "How many actions did {robot} not manage{when}?"),
        ("the number of errors of {robot}{when}", "how many of {robot}'s actions did not work{when}"),
        ("error count for {robot}{when}?", "{robot} failed tasks{when}?")),
    ("state", "at_base"): (
        ("Is {robot} parked in the home area{when}?", "Has {robot} got back to the start zone{when}?",
         "Is {robot} inside the end zone yet{when}?", "Is {robot} at its base{when}?"),
        ("whether {robot} is parked at home{when}", "if {robot} got back to base{when}"),
        ("{robot} back at base{when}?", "{robot} parked home{when}?")),
    ("state", "funny_action"): (
        ("Has {robot} shown its costume{when}?", "Did {robot} do its end-of-match disguise{when}?",
         "Is {robot} wearing the disguise{when}?", "Did {robot} manage the funny action{when}?"),
        ("whether {robot} showed the costume{when}", "if {robot} did its disguise{when}"),
        ("{robot} costume{when}?", "{robot} funny action status{when}?")),
    ("state", "tree_status"): (
        ("What state is {robot}'s behavior tree in{when}?", "Is {robot}'s BT done or still going{when}?",
         "Has {robot} completed its plan{when}?", "Did {robot}'s mission fail{when}?",
         "Is {robot} finished with its program{when}?"),
        ("what state {robot}'s tree is in{when}", "whether {robot}'s BT is still going{when}",
         "if {robot} completed its plan{when}"),
        ("{robot} BT state{when}?", "{robot} mission status{when}?")),
    ("state", "estimate"): (
        ("What total did {robot} say we would get{when}?", "What score did {robot} call out{when}?",
         "What number did {robot} announce for the score{when}?", "Did {robot} announce any score{when}?"),
        ("how many points {robot} said it expects{when}", "what score {robot} called out{when}"),
        ("{robot} score call{when}?", "points announced by {robot}{when}?")),
    ("location", "robot"): (
        ("In which part of the table is {robot}{when}?", "Whereabouts is {robot}{when}?",
         "Where on the field is {robot}{when}?", "Which area is {robot} in{when}?", "Where has {robot} got to{when}?",
         "What's {robot}'s current location{when}?"),
        ("which part of the field {robot} is in{when}", "where on the field {robot} is{when}",
         "the whereabouts of {robot}{when}"),
        ("{robot} whereabouts{when}?", "{robot} area{when}?", "{robot} where{when}?")),
    ("location", "opponent"): (
        ("Which part of the field is {opp} in{when}?", "Whereabouts is {opp}{when}?",
         "Where on the field did we see {opp}{when}?", "Where has {opp} got to{when}?"),
        ("which part of the field {opp} is in{when}", "the whereabouts of {opp}{when}"),
        ("{opp} whereabouts{when}?", "{opp} area{when}?")),
    ("why_failed", "last_failure"): (
        ("How come {robot} failed{when}?", "What stopped {robot}{when}?",
         "Explain why {robot} failed{when}.", "What was the cause of {robot}'s last failure{when}?",
         "What happened to {robot}'s last action{when}?", "Why couldn't {robot} finish its action{when}?"),
        ("how come {robot}'s action did not work{when}", "what stopped {robot}{when}", "the cause of {robot}'s last failed action{when}"),
        ("cause of {robot}'s failure{when}?", "{robot} what went wrong{when}?")),
    ("doing", "now"): (
        ("What is {robot} up to right now{when}?", "What task is {robot} on{when}?",
         "What's {robot} currently executing{when}?", "Which action is {robot} running{when}?"),
        ("what {robot} is up to{when}", "which action {robot} is running{when}", "what task {robot} was on{when}"),
        ("{robot} current task{when}?", "{robot} doing what{when}?")),
    ("next", "next_action"): (
        ("What does {robot} do after the current action{when}?", "What's {robot} gonna do after this task{when}?",
         "What is {robot}'s upcoming action{when}?", "Which action follows for {robot}{when}?",
         "What is {robot} planned to do afterwards{when}?"),
        ("what {robot} does after the current action{when}", "what {robot} is going to do afterwards{when}",
         "which action comes after this for {robot}{when}"),
        ("{robot} upcoming action{when}?", "{robot} then what{when}?")),
    ("score", "total"): (
        ("What's the current score of our team{when}?", "How are we doing on points{when}?",
         "How many points have we earned{when}?", "What do we have on the scoreboard{when}?"),
        ("how many points we have earned{when}", "what our team's score is{when}"),
        ("Our total{when}?", "Points so far{when}?")),
    ("score", "part"): (
        ("How many points did we get from {part}{when}?", "What did {part} bring us{when}?",
         "How much of the score is {part}{when}?"),
        ("how many points we got from {part}{when}", "how much of our score is {part}{when}"),
        ("{part}: points{when}?", "Value of {part}{when}?")),
    ("score", "opponent"): (
        ("What's the score of the opposing team{when}?", "How many points has the enemy got{when}?",
         "How many points are the opponents on{when}?", "What do they have on the scoreboard{when}?"),
        ("how many points the opposing team has{when}", "what the enemy's score is{when}"),
        ("Enemy score{when}?", "Opposing team's points{when}?")),
    ("compare", "any"): (
        ("Compare {a} and {b} on {noun}{when}.", "Which robot of ours {verb} the most {noun}{when}?",
         "Which of the two {verb} more {noun}{when}?", "Who is ahead on {noun}, {a} or {b}{when}?",
         "Did {a} or {b} {inf} more {noun}{when}?"),
        ("which of them {verb} the most {noun}{when}", "who is ahead on {noun}{when}",
         "which of the two robots {verb} more {noun}{when}"),
        ("{noun}, {a} vs {b}{when}?", "Most {noun}: {a} or {b}{when}?")),
}
# A third set, after the second evaluation on C and D: past-tense "what did it do", "going to do after the
# current task", "scored" for our own points, "compare the number of", states of a "BT", score guesses.
ROUND_3_KERNELS: dict[tuple[str, str], Kernel] = {
    ("doing", "now"): (
        ("What was {robot} busy doing{when}?", "What was {robot} up to{when}?", "What has {robot} been doing{when}?",
         "What did {robot} get up to{when}?", "Which task was {robot} on{when}?"),
        ("what {robot} did{when}", "what {robot} has been doing{when}"),
        ("{robot} activity now{when}?", "{robot}: doing{when}?")),
    ("next", "next_action"): (
        ("What's {robot} going to do after the current task{when}?", "What will {robot} do after this action{when}?",
         "After the current task, what does {robot} do{when}?", "What's {robot}'s plan after this step{when}?",
         "What's the following action for {robot}{when}?"),
        ("what {robot} is going to do after the current task{when}", "what {robot} has planned next{when}",
         "what comes after the current task for {robot}{when}"),
        ("{robot} after current task{when}?", "{robot} following action{when}?")),
    ("score", "total"): (
        ("How many points has our side scored{when}?", "How many points have we scored{when}?",
         "What has our team scored{when}?", "How many points did we score{when}?", "How much have we scored{when}?"),
        ("how many points our team has scored{when}", "what we have scored{when}"),
        ("Points scored by us{when}?", "Our team's points{when}?")),
    ("score", "opponent"): (
        ("How many points has the other side scored{when}?", "What has the other team scored{when}?",
         "How much did the enemy score{when}?"),
        ("how many points the opponents have scored{when}", "what the other team scored{when}"),
        ("Points scored by them{when}?", "The opponents' points{when}?")),
    ("score", "part"): (
        ("How much have we earned through {part}{when}?", "How many points did {part} make{when}?",
         "What did we get for {part}{when}?"),
        ("how much we earned with {part}{when}", "what we got for {part}{when}"),
        ("Earned with {part}{when}?", "Points made by {part}{when}?")),
    ("state", "tree_status"): (
        ("What's the state of {robot}'s BT{when}?", "In what state is {robot}'s behavior tree{when}?",
         "Where is {robot}'s tree at{when}?", "Is {robot}'s BT running or finished{when}?"),
        ("the state of {robot}'s BT{when}", "whether {robot}'s tree is running or finished{when}"),
        ("{robot} tree state{when}?", "state of {robot}'s BT{when}?")),
    ("state", "estimate"): (
        ("What was the score guess of {robot}{when}?", "What score did {robot} guess{when}?",
         "What was the guessed score from {robot}{when}?", "Which estimate did {robot} call{when}?"),
        ("the score {robot} guessed{when}", "what estimate {robot} gave for our points{when}"),
        ("{robot} guess{when}?", "{robot} score guess{when}?")),
    ("compare", "any"): (
        ("Compare the number of {noun} of {a} and {b}{when}.", "Compare {a} with {b}: who {verb} more {noun}{when}?",
         "Of {a} and {b}, which {verb} more {noun}{when}?", "Which robot, {a} or {b}, {verb} the most {noun}{when}?"),
        ("the number of {noun} of {a} compared with {b}{when}", "which of {a} and {b} {verb} the most {noun}{when}"),
        ("{a} or {b}, more {noun}{when}?", "Compare {noun}: {a}, {b}{when}.")),
}
# A fourth set: yes/no forms of counts and states ("Did {robot} collide with anything?"),
# which the adapter read as other types; written before the qa adapter was continued on them.
ROUND_4_KERNELS: dict[tuple[str, str], Kernel] = {
    ("count", "collisions"): (
        ("Did {robot} collide with anything{when}?", "Has {robot} crashed into anything{when}?",
         "Did {robot} hit another robot{when}?", "Was {robot} in a crash{when}?"),
        ("whether {robot} collided with anything{when}", "if {robot} crashed{when}"),
        ("{robot} crashed{when}?", "{robot} any collisions{when}?")),
    ("count", "cakes_stolen"): (
        ("Did {robot} steal any cakes{when}?", "Has {robot} taken cakes from the opponents{when}?"),
        ("whether {robot} stole cakes{when}",),
        ("{robot} steals{when}?",)),
    ("count", "failures"): (
        ("Did any action of {robot} fail{when}?", "Has {robot} had any failures{when}?"),
        ("whether {robot} had failures{when}",),
        ("{robot} any failures{when}?",)),
    ("count", "unsorted_cakes"): (
        ("Did {robot} place any cakes that are not legendary{when}?", "Has {robot} built cakes off the recipe{when}?"),
        ("whether {robot} made non-legendary cakes{when}",),
        ("{robot} off-recipe cakes{when}?",)),
    ("count", "sorted_cakes"): (
        ("Has {robot} made any legendary cakes{when}?", "Did {robot} finish a cake in recipe order{when}?"),
        ("whether {robot} built legendary cakes{when}",),
        ("{robot} any legendary cakes{when}?",)),
    ("state", "estimate"): (
        ("What score did {robot} say we would reach{when}?", "Has {robot} called out a score{when}?"),
        ("whether {robot} announced a score{when}",),
        ("{robot} announcement{when}?",)),
    ("state", "tree_status"): (
        ("Is {robot} done{when}?", "Has {robot} finished{when}?"),
        ("whether {robot} is done{when}",),
        ("{robot} finished{when}?",)),
}
LEAD_INS: tuple[str, ...] = ("Tell me", "Can you tell me", "Could you tell me", "I'd like to know", "I want to know",
                             "Do you know", "Please tell me", "Let me know", "I wonder", "Show me",
                             "Report", "Give me", "I need to know", "Check", "Find out", "Explain",
                             "Any idea", "Remind me")
FILLERS: tuple[str, ...] = ("Hey,", "So,", "Quick question:", "Okay,", "Operator here:", "Hi,")
_KEYBOARD = "qwertyuiopasdfghjklzxcvbnm"
KINDS_WITHOUT_ROBOT = frozenset({("score", "total"), ("score", "part"), ("score", "opponent")})


def _pick(rng: np.random.Generator, items: tuple[str, ...]) -> str:
    return items[int(rng.integers(len(items)))]


def _typo(rng: np.random.Generator, text: str, protect: set[str]) -> str:
    """Swap two adjacent letters of one longer word (one typo, as a hurried operator makes).

    Names and the time phrase (``protect``) stay whole: the robot and the time are read from them."""
    words = text.split(" ")
    long = [i for i, w in enumerate(words) if len(w) > 5 and w.isalpha() and w.lower() not in protect]
    if not long:
        return text
    i = long[int(rng.integers(len(long)))]
    w = words[i]
    j = int(rng.integers(1, len(w) - 2))
    words[i] = w[:j] + w[j + 1] + w[j] + w[j + 2:]
    return " ".join(words)

ROUNDS: tuple[dict[tuple[str, str], Kernel], ...] = (KERNELS, MORE_KERNELS, ROUND_3_KERNELS, ROUND_4_KERNELS)


def kernel(key: tuple[str, str]) -> Kernel:
    """Every round's wordings of one question type, direct, indirect and terse."""
    forms = [k.get(key, ((), (), ())) for k in ROUNDS]
    return tuple(sum((f[i] for f in forms), ()) for i in range(3))  # type: ignore[return-value]


def paraphrase(rng: np.random.Generator, key: tuple[str, str], slots: dict[str, str],
               time_phrase: str | None) -> str:
    """One wording of question type ``key`` with its slots filled; ``time_phrase`` like "at 40 s" or None."""
    direct, indirect, terse = kernel(key)
    form = float(rng.random())
    front_time = time_phrase is not None and rng.random() < 0.3
    when = "" if time_phrase is None or front_time else " " + time_phrase
    fill = {**slots, "when": when}
    if form < 0.55:
        text = _pick(rng, direct).format(**fill)
    elif form < 0.85:
        lead = _pick(rng, LEAD_INS)
        text = f"{lead} {_pick(rng, indirect).format(**fill)}" + ("?" if lead in ("Do you know", "Can you tell me",
                                                                               "Could you tell me") else ".")
    else:
        text = _pick(rng, terse).format(**fill)
    if front_time:
        text = f"{time_phrase[:1].upper()}{time_phrase[1:]}, {text[:1].lower()}{text[1:]}"
    if rng.random() < 0.1:
        text = f"{_pick(rng, FILLERS)} {text[:1].lower()}{text[1:]}"
    style = float(rng.random())
    if style < 0.15:
        text = text.lower()
    elif style < 0.25:
        text = text.rstrip("?.")
    if rng.random() < 0.05:
        protect = {w.lower() for v in [*slots.values(), time_phrase or ""] for w in v.replace("_", " ").split()}
        text = _typo(rng, text, protect | {"seconds", "second"})
    return text[:1].upper() + text[1:]
