start: ../schedules/designed.summary.md
