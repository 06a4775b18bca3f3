"""Independent PPO on ffr.BatchEnv with PyTorch, in one file (in the style of CleanRL's
ppo_continuous_action.py).

Every module is an agent; all share one actor and one critic, and each learns from its own
reward R_i (SPEC eq. 1): IPPO-1 of ffr's C++ trainer, written out plainly. The actor is a
Gaussian with a state-independent log-std per action component; the module executes the
sample clipped to [-1, 1]. A module-step is a sample while the module is active: once the
distributed protocol stops a module, its return ends and its later steps are not learned
from. Run from the repository:

    PYTHONPATH=build/python python3 python/examples/ppo_torch.py --task r2t --modules 6

It prints one line per iteration and stops at --total-steps, --time-limit or once the
training MC (mean over the last --mc-window finished episodes) reaches --target-mc.
"""

import argparse
import time
from collections import deque

import numpy as np
import torch
import torch.nn as nn

import ffr


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--task", default="r2t", help="ffr task: r2t, r2a, r2phi or START:TARGET")
    p.add_argument("--modules", type=int, default=6, help="modules per world")
    p.add_argument("--worlds", type=int, default=16, help="worlds stepped together")
    p.add_argument("--threads", type=int, default=2, help="threads that step the worlds")
    p.add_argument("--torch-threads", type=int, default=1, help="PyTorch intra-op threads")
    p.add_argument("--seed", type=int, default=1, help="seeds the worlds and the networks")
    p.add_argument("--conflict-cost", type=float, default=0.0,
                   help="reward.c_c; this PPO learns from scratch, where ffr's default cost (3, for residual "
                        "control) makes the modules stay put. The recipe's other costs, reward.c_b and "
                        "reward.c_a, are off here for the same reason")
    p.add_argument("--total-steps", type=int, default=3_000_000, help="budget in agent-steps")
    p.add_argument("--time-limit", type=float, default=180.0, help="stop after this many seconds")
    p.add_argument("--target-mc", type=float, default=80.0, help="stop once the training MC reaches it (0: never)")
    p.add_argument("--mc-window", type=int, default=32, help="finished episodes in the training MC")
    p.add_argument("--rollout-steps", type=int, default=128, help="steps of every world per iteration")
    p.add_argument("--lr", type=float, default=3e-4, help="Adam learning rate")
    p.add_argument("--gamma", type=float, default=0.99, help="discount")
    p.add_argument("--gae-lambda", type=float, default=0.95, help="GAE lambda")
    p.add_argument("--epochs", type=int, default=4, help="passes over each rollout")
    p.add_argument("--minibatch", type=int, default=2048, help="samples per gradient step")
    p.add_argument("--clip", type=float, default=0.2, help="PPO ratio clip")
    p.add_argument("--vf-coef", type=float, default=0.5, help="weight of the value loss")
    p.add_argument("--max-grad-norm", type=float, default=0.5, help="gradient-norm clip")
    p.add_argument("--hidden", type=int, default=64, help="units per hidden layer (two layers)")
    p.add_argument("--log-std-init", type=float, nargs=3, default=[-0.5, -0.5, -1.5],
                   help="initial log-std of sigma1, sigma2, delta_link (small link noise: hold, not flicker)")
    p.add_argument("--log", default="", help="write the per-iteration summaries to this CSV file at the end")
    return p.parse_args(argv)


def mlp(inputs, hidden, outputs, last_gain):
    layers = [nn.Linear(inputs, hidden), nn.Tanh(), nn.Linear(hidden, hidden), nn.Tanh(), nn.Linear(hidden, outputs)]
    for layer in layers[::2]:
        nn.init.orthogonal_(layer.weight, np.sqrt(2))
        nn.init.zeros_(layer.bias)
    nn.init.orthogonal_(layers[-1].weight, last_gain)
    return nn.Sequential(*layers)


class Agent(nn.Module):
    def __init__(self, observation_size, hidden, log_std_init):
        super().__init__()
        self.critic = mlp(observation_size, hidden, 1, 1.0)
        self.actor_mean = mlp(observation_size, hidden, ffr.ACTION_SIZE, 0.01)
        self.actor_log_std = nn.Parameter(torch.tensor(log_std_init, dtype=torch.float32))

    def value(self, obs):
        return self.critic(obs).squeeze(-1)

    def act(self, obs, action=None):
        dist = torch.distributions.Normal(self.actor_mean(obs), self.actor_log_std.exp())
        if action is None:
            action = dist.sample()
        return action, dist.log_prob(action).sum(-1), self.value(obs)


def train(args):
    """Trains until a stop condition; returns the list of per-iteration summaries."""
    torch.manual_seed(args.seed)
    torch.set_num_threads(args.torch_threads)
    env = ffr.BatchEnv(args.task, worlds=args.worlds, modules=args.modules, threads=args.threads, seed=args.seed,
                       overrides={"reward.c_c": args.conflict_cost, "reward.c_b": 0.0, "reward.c_a": 0.0})
    W, N, T, O = env.worlds, env.modules, args.rollout_steps, env.observation_size
    agent = Agent(O, args.hidden, args.log_std_init)
    optimizer = torch.optim.Adam(agent.parameters(), lr=args.lr, eps=1e-5)

    obs = torch.zeros((T, W, N, O))
    actions = torch.zeros((T, W, N, ffr.ACTION_SIZE))
    log_probs, rewards, values = torch.zeros((T, W, N)), torch.zeros((T, W, N)), torch.zeros((T, W, N))
    dones, valid = torch.zeros((T, W, N)), torch.zeros((T, W, N), dtype=torch.bool)

    next_obs = torch.from_numpy(env.reset().copy())
    finished = deque(maxlen=args.mc_window)
    history, agent_steps, start = [], 0, time.time()
    while agent_steps < args.total_steps and time.time() - start < args.time_limit:
        for t in range(T):  # the rollout: T steps of every world
            obs[t] = next_obs
            valid[t] = torch.from_numpy(env.active.astype(bool))
            with torch.no_grad():
                actions[t], log_probs[t], values[t] = agent.act(next_obs)
            env.step(actions[t].numpy())
            rewards[t] = torch.from_numpy(env.rewards.copy())
            ended = torch.from_numpy(env.dones.astype(bool))[:, None] | ~torch.from_numpy(env.active.astype(bool))
            dones[t] = ended.float()
            next_obs = torch.from_numpy(env.observations.copy())
            agent_steps += int(valid[t].sum())
            finished.extend(env.final_metrics(b) for b in np.flatnonzero(env.dones))

        with torch.no_grad():  # GAE; a module's chain ends where done is set
            next_value = agent.value(next_obs)
            advantages, last = torch.zeros_like(rewards), torch.zeros((W, N))
            for t in reversed(range(T)):
                following = next_value if t == T - 1 else values[t + 1]
                delta = rewards[t] + args.gamma * following * (1 - dones[t]) - values[t]
                last = delta + args.gamma * args.gae_lambda * (1 - dones[t]) * last
                advantages[t] = last
            returns = advantages + values

        b_obs, b_actions, b_log_probs = obs[valid], actions[valid], log_probs[valid]
        b_advantages, b_returns, b_values = advantages[valid], returns[valid], values[valid]
        samples = b_obs.shape[0]
        for _ in range(args.epochs):  # the PPO update
            for idx in torch.randperm(samples).split(args.minibatch):
                _, new_log_prob, new_value = agent.act(b_obs[idx], b_actions[idx])
                ratio = (new_log_prob - b_log_probs[idx]).exp()
                adv = b_advantages[idx]
                # The population std: the last minibatch may hold a single sample.
                adv = (adv - adv.mean()) / (adv.std(unbiased=False) + 1e-8)
                policy_loss = -torch.min(ratio * adv, ratio.clamp(1 - args.clip, 1 + args.clip) * adv).mean()
                value_loss = 0.5 * (new_value - b_returns[idx]).pow(2).mean()
                optimizer.zero_grad()
                (policy_loss + args.vf_coef * value_loss).backward()
                nn.utils.clip_grad_norm_(agent.parameters(), args.max_grad_norm)
                optimizer.step()

        elapsed = time.time() - start
        mc = float(np.mean([m["congruence"] for m in finished])) if finished else float("nan")
        cr = float(np.mean([m["conflict_rate"] for m in finished])) if finished else float("nan")
        history.append({"agent_steps": agent_steps, "seconds": elapsed, "MC": mc, "CR": cr, "episodes": len(finished)})
        print(f"{agent_steps} agent-steps · {agent_steps / elapsed:.3g}/s · {elapsed:.0f} s · "
              f"training MC {mc:.1f} · CR {cr:.1f} ({len(finished)} episodes)", flush=True)
        if args.target_mc > 0 and len(finished) == finished.maxlen and mc >= args.target_mc:
            print(f"reached training MC {mc:.1f} >= {args.target_mc:g} after {agent_steps} agent-steps in {elapsed:.0f} s")
            break
    return history


def write_log(path, history):
    with open(path, "w") as f:
        f.write("agent_steps,seconds,MC,CR,episodes\n")
        for h in history:
            f.write(f"{h['agent_steps']},{h['seconds']:.4f},{h['MC']:.4f},{h['CR']:.4f},{h['episodes']}\n")


if __name__ == "__main__":
    arguments = parse_args()
    summaries = train(arguments)
    if arguments.log:
        write_log(arguments.log, summaries)
