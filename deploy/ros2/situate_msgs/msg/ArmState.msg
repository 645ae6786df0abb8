string arm                      # "right", "left"
string holding                  # "" when free
