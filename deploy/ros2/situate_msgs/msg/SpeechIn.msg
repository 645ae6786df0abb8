# Something the robot heard: the transcription and, when the robot understood it, its meaning
# as a term in the domain's words ("request(soda)"); "" leaves it to Situate's interpretation.
uint64 utterance_id
string transcript
string meaning
string order_id                 # "" when it is not an order
float64 confidence
