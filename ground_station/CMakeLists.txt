# ground_station
