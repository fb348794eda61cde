"""The learning layer, the only one that imports torch: the vector Q-net (`qnet`), cross-criticism
Q-learning (`learner`), a learner built for a config and opened from a run folder (`build`),
training configurations (`config`), episodes side by side (`rollouts`), the training loop
(`training`), run folders on disk (`runfolder`), live logs (`livelog`), and selectors over the
learned behaviours with the policy users drive (`selection`, `policy`)."""
